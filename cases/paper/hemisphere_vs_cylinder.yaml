# Fig. 13 (§5.3.3): a hemispherical and a cylindrical tank of radius 3 m holding the same liquid
# volume (49.5 m^3: liquid heights 2.75 m and 1.7506 m; cases/paper_hemisphere_vs_cylinder.yaml),
# one at a time on supply80 in the §5.2 baseline sea; geometry and filling zipped; 3 realisations.
#   slosh sweep cases/paper/hemisphere_vs_cylinder.yaml -o outputs/paper/hemisphere_vs_cylinder
case: supply80_hemisphere.yaml
mode: zip
seeds: 3
axes:
  tanks.0.geometry:
    values: [{type: hemisphere, radius: 3.0}, {type: cylinder, radius: 3.0, height: 3.5}]
    labels: [hemisphere, cylinder]
  tanks.0.fill: [0.9166666666666666, 0.5001755]
