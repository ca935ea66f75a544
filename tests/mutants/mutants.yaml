# Mutants of the physical terms (make mutants; runner: tests/mutants/run.py).
#
# Each mutant perturbs one sign or factor in a copy of the repository; the quick test suite must
# then fail. Keys: name (unique), file (repository path), original (exact text, must occur
# exactly once in the file), replacement, physics (one line: the term and where it comes from),
# tests (optional: test files or node ids run first to fail fast; the rest of the quick suite
# follows if they pass).

# ------------------------------------------------------------------ forcing (FE right-hand side)
- name: fem-B-rot-x
  file: slosh_cli/fem/assembly.py
  original: "Ball = Lw + np.vstack([f.assemble(fb_fs) for f in _RIGID])"
  replacement: "Ball = (Lw + np.vstack([f.assemble(fb_fs) for f in _RIGID])) * np.array([1.0, 1.0, 1.0, -1.0, 1.0, 1.0])[:, None]"
  physics: "sign of B's column 3 alone (not the wall loads L): the roll-acceleration forcing −ρ ∮ N (x × n)_x dΓ (paper eq. 8)"
  tests: [tests/tank/test_response.py, tests/tank/test_modal.py, tests/kernels/test_modal_newmark.py]
- name: fem-B-rot-y
  file: slosh_cli/fem/assembly.py
  original: "Ball = Lw + np.vstack([f.assemble(fb_fs) for f in _RIGID])"
  replacement: "Ball = (Lw + np.vstack([f.assemble(fb_fs) for f in _RIGID])) * np.array([1.0, 1.0, 1.0, 1.0, -1.0, 1.0])[:, None]"
  physics: "sign of B's column 4 alone (not the wall loads L): the pitch-acceleration forcing −ρ ∮ N (x × n)_y dΓ (paper eq. 8)"
  tests: [tests/tank/test_response.py, tests/tank/test_modal.py, tests/kernels/test_modal_newmark.py]
- name: fem-B-rot-z
  file: slosh_cli/fem/assembly.py
  original: "Ball = Lw + np.vstack([f.assemble(fb_fs) for f in _RIGID])"
  replacement: "Ball = (Lw + np.vstack([f.assemble(fb_fs) for f in _RIGID])) * np.array([1.0, 1.0, 1.0, 1.0, 1.0, -1.0])[:, None]"
  physics: "sign of B's column 5 alone (not the wall loads L): the yaw-acceleration forcing −ρ ∮ N (x × n)_z dΓ (paper eq. 8)"
  tests: [tests/tank/test_response.py, tests/tank/test_modal.py, tests/kernels/test_modal_newmark.py]
- name: fem-forms-rot-x
  file: slosh_cli/fem/assembly.py
  original: "forms.append(LinearForm(lambda v, w: v * (w.x[1] * w.n[2] - w.x[2] * w.n[1])))"
  replacement: "forms.append(LinearForm(lambda v, w: -v * (w.x[1] * w.n[2] - w.x[2] * w.n[1])))"
  physics: "sign of the form ∮ N (x × n)_x dΓ shared by B's column 3 and the wall moment M_x of L (paper eq. 8, 11)"
  tests: ["tests/tank/test_response.py::test_static_heel"]
- name: fem-B-rho-sign
  file: slosh_cli/fem/assembly.py
  original: "B=-rho * Ball.T,"
  replacement: "B=rho * Ball.T,"
  physics: "sign of ρ in the 3D forcing B = −ρ ∮ N n dΓ (∂p/∂n = −ρ a·n on the walls, paper eq. 5)"
  tests: [tests/fem/test_assembly.py, tests/tank/test_response.py]
- name: axisym-B-rho-factor
  file: slosh_cli/fem/axisym.py
  original: "B_all = -rho * _rigid_rows(fb_all, m, n_all).T"
  replacement: "B_all = -2.0 * rho * _rigid_rows(fb_all, m, n_all).T"
  physics: "factor ρ of the forcing of a tank of revolution (harmonic m; ∂p/∂n = −ρ a·n)"
  tests: [tests/fem/test_axisym.py, tests/kernels/test_modal_newmark.py]
- name: response-m1-sin-roll
  file: slosh_cli/tank/response.py
  original: "S[0, 1], S[4, 3] = 1.0, -1.0"
  replacement: "S[0, 1], S[4, 3] = 1.0, 1.0"
  physics: "the m = 1 sin component is driven by −α_x (q_sin = [a_y, 0, 0, 0, −α_x, 0])"
  tests: [tests/tank/test_response.py, tests/tank/test_modal.py]
- name: response-m1-sin-sway
  file: slosh_cli/tank/response.py
  original: "S[0, 1], S[4, 3] = 1.0, -1.0"
  replacement: "S[0, 1], S[4, 3] = -1.0, -1.0"
  physics: "the m = 1 sin component is driven by +a_y (rotated copy of the cos component)"
  tests: [tests/tank/test_response.py, tests/tank/test_modal.py]
- name: response-m1-sin-load-mx
  file: slosh_cli/tank/response.py
  original: "T[1, 0], T[3, 4] = 1.0, -1.0"
  replacement: "T[1, 0], T[3, 4] = 1.0, 1.0"
  physics: "the sin component's roll moment M_x = −M_y(p_s) of a tank of revolution"
  tests: [tests/tank/test_response.py, tests/tank/test_modal.py]
- name: lever-arm
  file: slosh_cli/tank/response.py
  original: "a_o = acc[:, :3] + np.cross(acc[:, 3:], r)"
  replacement: "a_o = acc[:, :3] - np.cross(acc[:, 3:], r)"
  physics: "acceleration of the tank origin a_O = a_CO + α × r_T (rigid-body kinematics)"
  tests: [tests/tank/test_response.py, tests/tank/test_motion.py]

# ------------------------------------------------------------------ gravity
- name: fem-fs-mass-g
  file: slosh_cli/fem/assembly.py
  original: "M = M + mass.assemble(fb_fs) / g"
  replacement: "M = M + mass.assemble(fb_fs) / (2.0 * g)"
  physics: "free-surface mass (1/g) ∫ N N dΓ of the 3D model (∂p/∂z = −p̈/g, paper eq. 6)"
  tests: [tests/fem/test_assembly.py]
- name: axisym-fs-mass-g
  file: slosh_cli/fem/axisym.py
  original: "M = M + _mass_r.assemble(fb_fs) / g"
  replacement: "M = M + _mass_r.assemble(fb_fs) / (2.0 * g)"
  physics: "free-surface mass (1/g) ∫ N N r dr of a tank of revolution (paper eq. 6)"
  tests: [tests/fem/test_axisym.py]
- name: heel-pitch
  file: slosh_cli/tank/response.py
  original: "q[:, 0] -= g * theta[:, 1]"
  replacement: "q[:, 0] += g * theta[:, 1]"
  physics: "gravity heel term q_x = −g θ_y of a pitched tank (keeps the surface level in NED)"
  tests: [tests/tank/test_response.py, tests/tank/test_modal.py]
- name: heel-roll
  file: slosh_cli/tank/response.py
  original: "q[:, 1] += g * theta[:, 0]"
  replacement: "q[:, 1] -= g * theta[:, 0]"
  physics: "gravity heel term q_y = +g θ_x of a rolled tank (static heel (m g z_G + ρ g i_T) φ)"
  tests: [tests/tank/test_response.py, tests/tank/test_modal.py]

# ------------------------------------------------------------------ vessel: restoring, damping
- name: rhs-restoring-sign
  file: slosh_cli/vessel/dynamics.py
  original: "- (p.D_nu + p.D_L) @ nu_t - p.G @ eta"
  replacement: "- (p.D_nu + p.D_L) @ nu_t + p.G @ eta"
  physics: "hydrostatic restoring −G η in the equations of motion (Fossen 2011 eq. 7.1)"
  tests: [tests/vessel/test_dynamics.py]
- name: rhs-damping-sign
  file: slosh_cli/vessel/dynamics.py
  original: "+ u[6:] - (p.D_nu + p.D_L) @ nu_t"
  replacement: "+ u[6:] + (p.D_nu + p.D_L) @ nu_t"
  physics: "linear damping −D ν in the equations of motion (Fossen 2011 eq. 7.1)"
  tests: [tests/vessel/test_dynamics.py]
- name: linear-restoring-sign
  file: slosh_cli/vessel/dynamics.py
  original: "A[6:12, :6] = -p.M_inv @ p.G"
  replacement: "A[6:12, :6] = p.M_inv @ p.G"
  physics: "−M⁻¹ G of the linear state-space model (Fossen 2011 §6.1)"
  tests: [tests/vessel/test_dynamics.py, tests/runs/test_ship_vessel.py]
- name: linear-damping-DL
  file: slosh_cli/vessel/dynamics.py
  original: "A[6:12, 6:12] = -p.M_inv @ (p.D_nu + p.D_L)"
  replacement: "A[6:12, 6:12] = -p.M_inv @ (p.D_nu - p.D_L)"
  physics: "the viscous D_L in the linear model's damping −M⁻¹ (B + B_v + D_L)"
  tests: [tests/vessel/test_dynamics.py, tests/runs/test_ship_vessel.py]
- name: D-nu-viscous
  file: slosh_cli/vessel/dynamics.py
  original: "self.D_nu = self.B_c + self.B_v"
  replacement: "self.D_nu = self.B_c - self.B_v"
  physics: "the viscous roll damping B_v adds to the radiation damping in D(ν)"
  tests: [tests/vessel/test_dynamics.py, tests/runs/test_ship.py]
- name: roll-damping-factor-2
  file: slosh_cli/vessel/dynamics.py
  original: "B_v[3, 3] = 2.0 * roll_ratio * math.sqrt((M_RB[3, 3] + a44) * G[3, 3])"
  replacement: "B_v[3, 3] = 1.0 * roll_ratio * math.sqrt((M_RB[3, 3] + a44) * G[3, 3])"
  physics: "critical damping 2 √((I44 + A44) C44) of the viscous roll ratio (Fossen 2011 §4.1)"
  tests: [tests/vessel/test_dynamics.py, tests/cli/test_examples.py]
- name: mass-override-gm-shift
  file: slosh_cli/vessel/dynamics.py
  original: "G[3, 3] += db.g * dzg"
  replacement: "G[3, 3] -= db.g * dzg"
  physics: "C44 changes by g Δ(m z_g) when the mass or COG is overridden (a higher G: smaller GM)"
  tests: ["tests/runs/test_ship_vessel.py::test_mass_override_follows_the_metacentric_height"]

# ------------------------------------------------------------------ symmetry
- name: mirror-sway
  file: slosh_cli/vessel/dynamics.py
  original: "MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])"
  replacement: "MIRROR = np.array([1.0, 1.0, 1.0, -1.0, 1.0, -1.0])"
  physics: "port/starboard symmetry F(−β) = S F(β), sway changes sign"
  tests: [tests/vessel/test_dynamics.py, tests/runs/test_ship_vessel.py]
- name: mirror-roll
  file: slosh_cli/vessel/dynamics.py
  original: "MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])"
  replacement: "MIRROR = np.array([1.0, -1.0, 1.0, 1.0, 1.0, -1.0])"
  physics: "port/starboard symmetry F(−β) = S F(β), roll changes sign"
  tests: [tests/vessel/test_dynamics.py, tests/runs/test_ship_vessel.py]
- name: mirror-yaw
  file: slosh_cli/vessel/dynamics.py
  original: "MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])"
  replacement: "MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, 1.0])"
  physics: "port/starboard symmetry F(−β) = S F(β), yaw changes sign"
  tests: [tests/vessel/test_dynamics.py, tests/runs/test_ship_vessel.py]

# ------------------------------------------------------------------ wave excitation
- name: excitation-phase
  file: slosh_cli/vessel/dynamics.py
  original: "F = excitation_transfer(db, waves.omega, beta)"
  replacement: "F = np.conj(excitation_transfer(db, waves.omega, beta))"
  physics: "phase arg F of the first-order excitation (e^{+iωt} convention, Faltinsen 1990 ch. 3)"
  tests: [tests/runs/test_ship_vessel.py, tests/vessel/test_dynamics.py]
- name: drift-sign
  file: slosh_cli/vessel/dynamics.py
  original: "return r[:, :6], (Pt * np.conj(Qt)).real"
  replacement: "return r[:, :6], -(Pt * np.conj(Qt)).real"
  physics: "sign of Newman's mean drift load Σ a_j² D_j (Faltinsen 1990 §5.6)"
  tests: [tests/runs/test_ship_vessel.py, tests/vessel/test_dynamics.py, tests/runs/test_ship.py]

# ------------------------------------------------------------------ wind and current
- name: wind-sway-sign
  file: slosh_cli/environment/wind.py
  original: "out[..., 1] = q * cy * a_lateral"
  replacement: "out[..., 1] = -q * cy * a_lateral"
  physics: "wind side force ½ ρ_a V² C_Y A_L (Fossen 2011 §8.1), Y > 0 to starboard"
  tests: [tests/environment/test_wind.py]
- name: wind-yaw-sign
  file: slosh_cli/environment/wind.py
  original: "out[..., 5] = q * cn * a_lateral * length"
  replacement: "out[..., 5] = -q * cn * a_lateral * length"
  physics: "wind yaw moment ½ ρ_a V² C_N A_L L (Fossen 2011 §8.1), N > 0 bow to starboard"
  tests: [tests/environment/test_wind.py]
- name: current-surge-factor
  file: slosh_cli/environment/current.py
  original: "out[..., 0] = -0.5 * rho * c_x * a_frontal * np.abs(u) * u"
  replacement: "out[..., 0] = -1.0 * rho * c_x * a_frontal * np.abs(u) * u"
  physics: "the ½ of the surge drag −½ ρ c_x A_F |u_r| u_r"
  tests: [tests/environment/test_current.py]
- name: current-sway-sign
  file: slosh_cli/environment/current.py
  original: "out[..., 1] = -0.5 * rho * c_y * draught * i0"
  replacement: "out[..., 1] = 0.5 * rho * c_y * draught * i0"
  physics: "cross-flow sway drag −½ ρ c_y T ∫ |v + x r| (v + x r) dx (Faltinsen 1990 ch. 5)"
  tests: [tests/environment/test_current.py, tests/kernels/test_closed_loop.py]

# ------------------------------------------------------------------ thrusters, allocation, DP
- name: allocation-arm-ly
  file: slosh_cli/vessel/allocation.py
  original: "cols.append([c, s, lx * s - ly * c])"
  replacement: "cols.append([c, s, lx * s + ly * c])"
  physics: "yaw moment arm −l_y X of a thrust component in the allocation matrix B (Fossen §11.2)"
  tests: [tests/vessel/test_allocation.py]
- name: allocation-arm-lx
  file: slosh_cli/vessel/allocation.py
  original: "cols.append([c, s, lx * s - ly * c])"
  replacement: "cols.append([c, s, -lx * s - ly * c])"
  physics: "yaw moment arm +l_x Y of a thrust component in the allocation matrix B (Fossen §11.2)"
  tests: [tests/vessel/test_allocation.py]
- name: allocation-effort-equal-weights
  file: slosh_cli/vessel/allocation.py
  original: "EFFORT_STEP = 0.01"
  replacement: "EFFORT_STEP = 0.0"
  physics: "unequal L1 weights of the extended components: one optimum of the saturated program (twin stern azimuths otherwise leave an edge of optima)"
  tests: [tests/vessel/test_allocation.py, tests/kernels/test_alloc_lp.py]
- name: thruster-force-yaw-arm
  file: slosh_cli/vessel/thrusters.py
  original: "Wx[:, 0], Wx[:, 4], Wx[:, 5] = 1.0, lz, -pos[:, 1]"
  replacement: "Wx[:, 0], Wx[:, 4], Wx[:, 5] = 1.0, lz, pos[:, 1]"
  physics: "delivered yaw moment N = Σ l_x Y − l_y X of the units"
  tests: [tests/vessel/test_thrusters.py]
- name: thruster-load-roll-arm
  file: slosh_cli/vessel/thrusters.py
  original: "K -= lz * fy"
  replacement: "K += lz * fy"
  physics: "roll moment −Σ l_z Y of thrusts acting below CO (r × f, body axes z down)"
  tests: [tests/vessel/test_thrusters.py, tests/kernels/test_closed_loop.py]
- name: dp-kp-sign
  file: slosh_cli/vessel/dp.py
  original: "K = np.hstack([-np.asarray(g.Kp, float), -Kd,"
  replacement: "K = np.hstack([np.asarray(g.Kp, float), -Kd,"
  physics: "proportional action τ = −K_p e of the DP controller (Fossen 2011 §12.2)"
  tests: [tests/vessel/test_dp.py, tests/kernels/test_closed_loop.py]

# ------------------------------------------------------------------ ship–tank coupling
- name: coupling-lever-arm
  file: slosh_cli/tank/interface.py
  original: "S_a[:3, 3:] = -R_BODY_TANK @ skew(r)  # α × r = −r × α"
  replacement: "S_a[:3, 3:] = R_BODY_TANK @ skew(r)  # α × r = −r × α"
  physics: "sign of the lever arm α × r_T in a tank's acceleration from the ship's (rigid-body kinematics)"
  tests: [tests/runs/test_coupled.py]
- name: coupling-heel-term-roll
  file: slosh_cli/tank/interface.py
  original: "S_x[1, 3] = g  # +g θ_t,x with θ_t,x = φ"
  replacement: "S_x[1, 3] = -g  # +g θ_t,x with θ_t,x = φ"
  physics: "sign of the heel gravity term +g φ in a tank's effective acceleration in the ship (free-surface effect on roll)"
  tests: ["tests/runs/test_coupled.py::test_static_heel_under_a_constant_moment_has_the_free_surface_correction"]
- name: coupling-heel-term-pitch
  file: slosh_cli/tank/interface.py
  original: "S_x[0, 4] = g  # −g θ_t,y with θ_t,y = −θ"
  replacement: "S_x[0, 4] = -g  # −g θ_t,y with θ_t,y = −θ"
  physics: "sign of the trim gravity term in a tank's effective acceleration in the ship"
  tests: [tests/runs/test_coupled.py]
- name: coupling-load-moment-arm
  file: slosh_cli/tank/interface.py
  original: "T[3:, :3] = skew(r) @ R_BODY_TANK"
  replacement: "T[3:, :3] = -skew(r) @ R_BODY_TANK"
  physics: "sign of r_T × F in the tank load on the ship about CO"
  tests: [tests/runs/test_coupled.py]
- name: coupling-weight-heel-moment
  file: slosh_cli/tank/interface.py
  original: "J[3, 3] = -z * mg"
  replacement: "J[3, 3] = z * mg"
  physics: "sign of the liquid's weight heel moment removed from the loaded ship's C44 (dry-ship bookkeeping)"
  tests: ["tests/runs/test_coupled.py::test_static_heel_under_a_constant_moment_has_the_free_surface_correction"]
- name: coupling-dry-mass
  file: slosh_cli/models/coupled.py
  original: "M_dry = p.M_RB - M_l"
  replacement: "M_dry = p.M_RB + 0.0 * M_l"
  physics: "the liquid's frozen mass taken out of the loaded ship (dry ship = loaded − liquids)"
  tests: ["tests/runs/test_coupled.py::test_a_full_tank_of_the_loaded_ship_keeps_its_heave_period"]
- name: coupling-newmark-D
  file: slosh_cli/kernels/modal_newmark.py
  original: "self.D = 1.0 / (1.0 + self.cg * self.two_zw + self.b * lam)"
  replacement: "self.D = 1.0 / (1.0 + self.cg * self.two_zw + 2.0 * self.b * lam)"
  physics: "the Newmark factor 1/(1 + ζωΔt + βΔt²λ) of the modal tanks inside the coupled step"
  tests: [tests/runs/test_coupled.py]
- name: coupling-closure-sign
  file: slosh_cli/kernels/step.py
  original: "Kmat = np.eye(6) - T.M_a @ (A6 @ Q_tau + Minv) - T.M_x @ Q_tau"
  replacement: "Kmat = np.eye(6) + T.M_a @ (A6 @ Q_tau + Minv) - T.M_x @ Q_tau"
  physics: "the implicit liquid inertia in the monolithic ship–tank step (the added-mass term of the 6 × 6 closure)"
  tests: [tests/runs/test_coupled.py]
- name: coupling-rao-tank-load-sign
  file: slosh_cli/runs/frequency.py
  original: "Xc[sl] = _solve_free(ship_impedance(p_dry, wb) - H[sl], F, free)"
  replacement: "Xc[sl] = _solve_free(ship_impedance(p_dry, wb) + H[sl], F, free)"
  physics: "sign of the tanks' load H(ω) in the coupled impedance of slosh rao"
  tests: [tests/runs/test_frequency.py]
- name: coupling-compiled-modal-update
  file: slosh_cli/kernels/compiled.py
  original: "a1 = D[kk] * (f - L[kk] * ES[kk] - Z[kk] * VS[kk])"
  replacement: "a1 = D[kk] * (f + L[kk] * ES[kk] - Z[kk] * VS[kk])"
  physics: "sign of the modal stiffness in the compiled kernel's Newmark update of the tanks"
  tests: [tests/kernels/test_compiled.py]
- name: waves-follow-mirror
  file: slosh_cli/vessel/wave_loads.py
  original: "mirror = np.where((b < 0)[:, None], MIRROR[None, :], 1.0)  # F(−β) = S F(β)"
  replacement: "mirror = np.where((b < 0)[:, None], 1.0, 1.0)  # F(−β) = S F(β)"
  physics: "the port–starboard mirror of the wave loads that follow the ship (negative relative headings)"
  tests: [tests/vessel/test_wave_loads.py]
- name: coupling-compiled-class-stiffness
  file: slosh_cli/kernels/compiled.py
  original: "f = g0[kk] * q0 + g1[kk] * q1 - L[kk] * es"
  replacement: "f = g0[kk] * q0 + g1[kk] * q1 + L[kk] * es"
  physics: "sign of the modal stiffness in the compiled kernel's class-by-class (undamped) tank step"
  tests: [tests/kernels/test_compiled.py]
- name: coupling-compiled-class-second-row
  file: slosh_cli/kernels/compiled.py
  original: "q1 = q[gb] if ng > 1 else 0.0  # a single row: g1 is g0, times 0"
  replacement: "q1 = 0.0  # a single row: g1 is g0, times 0"
  physics: "the second forcing row (pitch of a surge mode, roll of a sway mode) in the class-by-class tank step"
  tests: [tests/kernels/test_compiled.py]
- name: coupling-compiled-drift-dofs
  file: slosh_cli/kernels/compiled.py
  original: "ddofs = np.flatnonzero(np.any(D != 0.0, axis=(0, 2))) if waves.drift else []"
  replacement: "ddofs = np.flatnonzero(np.any(D != 0.0, axis=(0, 2)))[:2] if waves.drift else []"
  physics: "the yaw drift moment in the compiled wave loads (the DOFs of the drift sums)"
  tests: [tests/kernels/test_compiled.py]
- name: modal-sparsify-tolerance
  file: slosh_cli/tank/modal.py
  original: "return np.where(_beyond(x * w, tol), x, 0.0)"
  replacement: "return np.where(_beyond(x * w, 1e-4), x, 0.0)"
  physics: "sparsify cutting real (not round-off) modal forces and wall loads"
  tests: [tests/tank/test_modal.py]
# ------------------------------------------------------------------ hull meshes and hydrostatics
- name: hydro-heel-rotation-sign
  file: slosh_cli/vessel/hydro/meshes.py
  original: "Rx = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])"
  replacement: "Rx = np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])"
  physics: "heel φ > 0 puts starboard down (Fossen 2011 eq. 2.18): the waterline of a heeled hull"
  tests: [tests/vessel/hydro/test_hydrostatics.py]
- name: hydro-kb-height
  file: slosh_cli/vessel/hydro/hydrostatics.py
  original: "return self.draft - float(self.centre_of_buoyancy[2])"
  replacement: "return self.draft + float(self.centre_of_buoyancy[2])"
  physics: "KB = T − z_B (z down from the free surface): the height of the centre of buoyancy"
  tests: [tests/vessel/hydro/test_hydrostatics.py]
- name: hydro-bm-centroid-axis
  file: slosh_cli/vessel/hydro/hydrostatics.py
  original: "return (self.i_xx - self.waterplane_area * yf**2) / self.volume"
  replacement: "return (self.i_xx + self.waterplane_area * yf**2) / self.volume"
  physics: "BM_T = I_T/∇ about the waterplane's centroid (parallel-axis term of an off-centre waterplane)"
  tests: [tests/vessel/hydro/test_hydrostatics.py]
- name: hydro-restoring-frame
  file: slosh_cli/vessel/hydro/hydrostatics.py
  original: "    return S6 @ C @ S6"
  replacement: "    return C"
  physics: "the restoring matrix turned from the BEM frame (z up, y port) into body axes (S6)"
  tests: [tests/vessel/hydro/test_hydrostatics.py]
# ------------------------------------------------------------------ databases of other tools
- name: conventions-heading-map
  file: slosh_cli/vessel/hydro/conventions.py
  original: "return np.mod(-np.asarray(beta_src, float), 2 * np.pi)"
  replacement: "return np.mod(np.asarray(beta_src, float), 2 * np.pi)"
  physics: "heading β = −β_src: WAMIT's and Capytaine's propagation angle towards port vs slosh's towards starboard"
  tests: [tests/vessel/hydro/test_capytaine_nc.py, tests/vessel/hydro/test_wamit.py]
- name: conventions-capytaine-conjugate
  file: slosh_cli/vessel/hydro/conventions.py
  original: "    conjugate=True,"
  replacement: "    conjugate=False,"
  physics: "Capytaine's e^{−iωt} made slosh's e^{+iωt} by the complex conjugate"
  tests: [tests/vessel/hydro/test_capytaine_nc.py]
- name: conventions-wamit-added-mass-exponent
  file: slosh_cli/vessel/hydro/conventions.py
  original: '"added_mass": (3, 4, 5),'
  replacement: '"added_mass": (3, 4, 4),'
  physics: "WAMIT's added mass A = Ā ρ L^5 between rotations (User Manual §4.2)"
  tests: [tests/vessel/hydro/test_wamit.py]
- name: conventions-wamit-restoring-exponent
  file: slosh_cli/vessel/hydro/conventions.py
  original: '"hydrostatic_stiffness": (2, 3, 4),'
  replacement: '"hydrostatic_stiffness": (3, 4, 5),'
  physics: "WAMIT's restoring C = C̄ ρ g L^k, k = 2, 3, 4 (User Manual §4.2; Capytaine 3.0 writes 3, 4, 5)"
  tests: [tests/vessel/hydro/test_wamit.py]
- name: conventions-reference-shift
  file: slosh_cli/vessel/hydro/conventions.py
  original: "H[:3, 3:] = -skew(r)"
  replacement: "H[:3, 3:] = skew(r)"
  physics: "the motion of a point P = O + r, v_P = v_O + ω × r (Fossen 2011 eq. 3.29): moving the reference point"
  tests: [tests/vessel/hydro/test_capytaine_nc.py]
- name: imported-kramers-kronig-sign
  file: slosh_cli/vessel/hydro/imported.py
  original: "est.append(Aw - 2 / math.pi * (i1 + i2 + i3))"
  replacement: "est.append(Aw + 2 / math.pi * (i1 + i2 + i3))"
  physics: "A(ω) − A(∞) = (2/π) PV∫ B(ν)/(ν² − ω²) dν (Kramers–Kronig; Kotik & Mangulis 1962)"
  tests: [tests/vessel/hydro/test_imported.py]
- name: imported-rao-roll-damping
  file: slosh_cli/vessel/hydro/imported.py
  original: "H = -(w**2) * (M + A[i]) + 1j * w * (B[i] + Bv) + C"
  replacement: "H = -(w**2) * (M + A[i]) - 1j * w * (B[i] + Bv) + C"
  physics: "the damping term +iωB of the motion RAOs in e^{+iωt}"
  tests: [tests/vessel/hydro/test_imported.py, tests/vessel/hydro/test_capytaine_nc.py]
# ------------------------------------------------------------------ loading conditions
- name: loading-free-surface-loss
  file: slosh_cli/models/loading.py
  original: "return sum(q.density * q.i_t for q in self.liquids) / (self.rho * self.state.volume)"
  replacement: "return sum(q.density * q.i_t for q in self.liquids) / (self.rho * self.state.volume) * 2.0"
  physics: "free-surface loss of GM ρ_l i_T/(ρ∇) (Biran 2003 §6.9)"
  tests: [tests/models/test_loading.py]
- name: loading-keel-axes
  file: slosh_cli/models/loading.py
  original: "cog_keel = cog_ref - np.array([0.0, 0.0, t_ref])"
  replacement: "cog_keel = cog_ref + np.array([0.0, 0.0, t_ref])"
  physics: "ship-fixed positions from the reference waterline to keel axes: r_k = r − (0, 0, T_ref) (z down)"
  tests: [tests/models/test_loading.py]
- name: loading-tank-shift
  file: slosh_cli/models/loading.py
  original: "r_k = np.asarray(r_ref, float) - np.array([0.0, 0.0, self.reference_draft])"
  replacement: "r_k = np.asarray(r_ref, float)"
  physics: "a tank moves with the ship: floated at T its body z grows by T − T_ref"
  tests: [tests/models/test_loading.py]
- name: loading-liquid-cog-sign
  file: slosh_cli/models/loading.py
  original: "cog = np.asarray(t.position, float) + _R_BODY_TANK @ np.asarray(props.cg, float)"
  replacement: "cog = np.asarray(t.position, float) - _R_BODY_TANK @ np.asarray(props.cg, float)"
  physics: "the liquid's centre above the tank bottom (tank z up = body −z, docs/conventions.md)"
  tests: [tests/models/test_loading.py]
- name: loading-lightship-restoring
  file: slosh_cli/models/loading.py
  original: "C = restoring_matrix(st, ld.lightship_mass, g_e, ld.rho, db.g)"
  replacement: "C = restoring_matrix(st, ld.mass, g_e, ld.rho, db.g)"
  physics: "the database's restoring carries the lightship's weight only (the liquids' come through the tanks)"
  tests: [tests/models/test_loading.py]
- name: wamit-rao-ulen
  file: slosh_cli/vessel/hydro/wamit.py
  original: "X = vector_to_source(np.asarray(rao, complex), WAMIT) * np.where(TRANSLATION, 1.0, ulen)"
  replacement: "X = vector_to_source(np.asarray(rao, complex), WAMIT) * np.where(TRANSLATION, ulen, 1.0)"
  physics: "WAMIT's .4 non-dimensional RAO: ξ/A translations, ξ L/A rotations (User Manual §4.6)"
  tests: [tests/io/test_rao_export.py]

# ------------------------------------------------------------------ acoustic modes (issue 25)
- name: acoustic-static-residual
  file: slosh_cli/models/tanks.py
  original: "        Xr = X - phi @ (gamma / lam[:, None])"
  replacement: "        Xr = X + phi @ (gamma / lam[:, None])"
  physics: "sign of the kept modes' static part taken out of the residual, p = Φ η + (X − Φ Λ⁻¹ Γ) q (the mode-acceleration method)"
  tests: ["tests/models/test_tanks.py::test_closed_compressible_box_against_the_exact_acoustic_response"]
- name: acoustic-modal-force
  file: slosh_cli/models/tanks.py
  original: "        gamma = phi.T @ B\n"
  replacement: "        gamma = -phi.T @ B\n"
  physics: "sign of the acoustic modes' force Γ = Φᵀ B (M p̈ + K p = B q)"
  tests: ["tests/models/test_tanks.py::test_closed_compressible_box_against_the_exact_acoustic_response"]

# ------------------------------------------------------------------ nonlinear tank model (issue 24)
- name: nonlinear-bernoulli-quadratic
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "        r = -0.5 * acc\n"
  replacement: "        r = 0.5 * acc\n"
  physics: "sign of −½ ∫ f_i |∇φ|² dA in the projected Bernoulli equation (Faltinsen et al. 2000 eq. 2.22)"
  tests: ["tests/tank/test_nonlinear_model.py::test_standing_wave_frequency_against_tadjbakhsh_keller"]
- name: nonlinear-kinematic-slope
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "(wz[j] - zx[j] * u[j] - zy[j] * v[j])"
  replacement: "(wz[j] + zx[j] * u[j] - zy[j] * v[j])"
  physics: "the slope term −ζ_x φ_x of the kinematic free-surface flux ∫ φ_n (φ_z − ∇ζ·∇φ) dA"
  tests: ["tests/tank/test_nonlinear_model.py::test_standing_wave_frequency_against_tadjbakhsh_keller"]
- name: nonlinear-kinematic-matrix-slope
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "T[i, j] = F[i, j] * S[i, j] - (zx[j] * Fx[i, j] + zy[j] * Fy[i, j]) * C[i, j]"
  replacement: "T[i, j] = F[i, j] * S[i, j] + (zx[j] * Fx[i, j] + zy[j] * Fy[i, j]) * C[i, j]"
  physics: "the slope term −∇ζ·∇φ_k of the kinematic matrix A_nk = ∫ φ_n (∂_zφ_k − ∇ζ·∇φ_k) dA (the coupled step's kinematic solve and accelerations)"
  tests: ["tests/kernels/test_nonlinear_tank.py::test_consistency_compiled_steps_against_numpy"]
- name: nonlinear-gravity-forcing
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "r -= G[i, 0] * q[0] + G[i, 1] * q[1] + G[i, 2] * (q[2] + g)"
  replacement: "r -= G[i, 0] * q[0] - G[i, 1] * q[1] + G[i, 2] * (q[2] + g)"
  physics: "sign of the sway forcing −G_iy a_y (∂S1/∂β · a: the effective gravity of a translating tank)"
  tests: ["tests/tank/test_nonlinear_model.py::test_small_amplitude_sway_follows_the_linear_analytic_solution"]
- name: nonlinear-coriolis-load
  file: slosh_cli/tank/nonlinear/model.py
  original: "    F = box.volume * Qt + S2 + np.cross(w, np.cross(w, S1)) + 2.0 * np.cross(w, Sd)"
  replacement: "    F = box.volume * Qt + S2 + np.cross(w, np.cross(w, S1)) + 1.0 * np.cross(w, Sd)"
  physics: "factor 2 of the Coriolis load 2 ω × Ṡ1 (numpy reference; the compiled-vs-numpy test sees it)"
  tests: ["tests/kernels/test_nonlinear_tank.py::test_consistency_compiled_steps_against_numpy"]

- name: nonlinear-pressure-sway-acceleration
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "- (qk[0] * xyz[p, 0] + qk[1] * xyz[p, 1] + qz * zp))"
  replacement: "- (qk[0] * xyz[p, 0] - qk[1] * xyz[p, 1] + qz * zp))"
  physics: "sign of the rigid-acceleration term −a·r of Bernoulli's equation in the tank frame at a wall point (the compiled pressure rows of the coupled and tank-only runs)"
  tests: ["tests/kernels/test_nonlinear_tank.py::test_consistency_compiled_pressure_against_numpy", "tests/runs/test_coupled_nonlinear.py::test_small_amplitude_coupled_run_reproduces_slosh_rao"]
- name: nonlinear-pressure-surface-constant
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "    c = -acc / wsum\n"
  replacement: "    c = acc / wsum\n"
  physics: "the Bernoulli constant c(t) that zeroes the mean pressure over the free surface (the constant the modal projection leaves free)"
  tests: ["tests/kernels/test_nonlinear_tank.py::test_consistency_compiled_pressure_against_numpy"]
- name: nonlinear-viscous-damping-sign
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "        rd[i] -= gam[i] * s[n + i]"
  replacement: "        rd[i] += gam[i] * s[n + i]"
  physics: "sign of the modal friction −γ_i R_i in the dynamic equation (β̈ + 2ζωβ̇ + ω²β = 0 in the linear limit; Faltinsen et al. 2000 §5)"
  tests: ["tests/tank/test_nonlinear_dissipation.py::test_free_decay_of_a_small_wave_is_the_damped_oscillator"]
- name: nonlinear-viscous-damping-factor
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "    rate = 2.0 * box.damping * box.omega if box.damping is not None else np.zeros(n)"
  replacement: "    rate = 1.0 * box.damping * box.omega if box.damping is not None else np.zeros(n)"
  physics: "factor 2 of the modal damping rate 2 ζ_i ω_i"
  tests: ["tests/tank/test_nonlinear_dissipation.py::test_free_decay_of_a_small_wave_is_the_damped_oscillator"]
- name: nonlinear-damping-in-acceleration
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "        tmp[i] -= gam[i] * s[n + i]  # Ṙ = B⁻¹ d0 − γ R"
  replacement: "        tmp[i] += gam[i] * s[n + i]  # Ṙ = B⁻¹ d0 − γ R"
  physics: "the modal friction in β̈ = b + H q of the coupled step (compiled against numpy with the terms acting)"
  tests: ["tests/kernels/test_nonlinear_tank.py::test_consistency_compiled_steps_against_numpy"]
- name: nonlinear-breaking-projection
  file: slosh_cli/kernels/nonlinear_tank.py
  original: "        br = nu_t * kappa[i] * kappa[i]"
  replacement: "        br = nu_t * kappa[i]"
  physics: "the projection ν_t κ_i² of the eddy-viscosity term ν_t ∇²u on mode i (Kennedy et al. 2000 eq. 31)"
  tests: ["tests/tank/test_nonlinear_dissipation.py::test_breaking_rate_is_the_eddy_viscosity_projection"]
- name: nonlinear-breaking-eddy-viscosity
  file: slosh_cli/tank/nonlinear/model.py
  original: "    return ramp * br.coefficient**2 * box.depth * float(np.max(np.abs(zeta_t)))"
  replacement: "    return ramp * br.coefficient * box.depth * float(np.max(np.abs(zeta_t)))"
  physics: "the mixing length squared δ_b² of ν_t = B δ_b² h η_t (Kennedy et al. 2000 eq. 31; numpy reference)"
  tests: ["tests/tank/test_nonlinear_dissipation.py::test_breaking_rate_is_the_eddy_viscosity_projection"]

- name: nonlinear-coupled-implicit-damping
  file: slosh_cli/kernels/nonlinear_coupled.py
  original: "        bN[i] = Dk * (b[i] + hg * bdd_n[i])"
  replacement: "        bN[i] = Dk * (b[i] - hg * bdd_n[i])"
  physics: "the velocity of the implicit damping −γ(β̇_{n+1} − β̇_e) = −½Δtγ(β̈_{n+1} − β̈_n) in the coupled step (second order)"
  tests: ["tests/kernels/test_nonlinear_coupled.py::test_coupled_step_damps_a_free_wave_as_the_damped_oscillator"]
# ------------------------------------------------------------------ checks before a run (issue 23)
- name: points-second-moment-x
  file: slosh_cli/geometry/points.py
  original: "[[area * L**3 / 12.0, 0.0, 0.0]"
  replacement: "[[area * L**3 / 6.0, 0.0, 0.0]"
  physics: "∫x² dV = A L³/12 of a prismatic liquid (the frozen liquid's pitch and yaw inertia before a run)"
  tests: [tests/geometry/test_points.py, tests/models/test_checks.py]
- name: points-second-moment-yz
  file: slosh_cli/geometry/points.py
  original: "iyz = np.sum((y * z1 + 2 * y * z + 2 * y1 * z1 + y1 * z) * c) / 24.0"
  replacement: "iyz = -np.sum((y * z1 + 2 * y * z + 2 * y1 * z1 + y1 * z) * c) / 24.0"
  physics: "sign of the product of area ∫yz dA of a polygon section (Bourke's polygon moments)"
  tests: [tests/geometry/test_points.py, tests/models/test_checks.py]
- name: points-revolution-r4
  file: slosh_cli/geometry/points.py
  original: "rr = np.pi / 4.0 * float(np.sum(w * r2 * r2))"
  replacement: "rr = np.pi / 2.0 * float(np.sum(w * r2 * r2))"
  physics: "∫x² dV = (π/4) ∫ r⁴ dz of a liquid of revolution"
  tests: [tests/geometry/test_points.py]
- name: checks-frozen-liquid-central
  file: slosh_cli/models/checks.py
  original: "J = rho * (second_moments(shape, tank.fill) - V * np.outer(cg, cg))"
  replacement: "J = rho * (second_moments(shape, tank.fill) + V * np.outer(cg, cg))"
  physics: "central second moments J = ρ(∫x xᵀ dV − V c cᵀ) (parallel-axis theorem) of the frozen liquid"
  tests: [tests/models/test_checks.py]
- name: checks-hull-section
  file: slosh_cli/models/checks.py
  original: "b * (1.0 - zt**n) ** (1.0 / n)"
  replacement: "b * (1.0 - zt**n)"
  physics: "the super-elliptic section |y/b|ⁿ + |z/T|ⁿ = 1 of the parametric ship hull (slosh hydro)"
  tests: [tests/models/test_checks.py]

# ------------------------------------------------------------------ validity of linear sloshing, statistics (issue 22)
- name: validity-zeta-over-depth
  file: slosh_cli/tank/validity.py
  original: '"zeta_over_depth": ratio(z, h),'
  replacement: '"zeta_over_depth": ratio(z, 2.0 * h),'
  physics: "the linear-validity measure max|ζ|/h (Faltinsen & Timokha 2009 ch. 5, 8; docs/validation.md)"
  tests: [tests/tank/test_validity.py, tests/io/test_validity.py]
- name: validity-zeta-over-breadth
  file: slosh_cli/tank/validity.py
  original: '"zeta_over_breadth": ratio(z, b),'
  replacement: '"zeta_over_breadth": ratio(z, h),'
  physics: "the steepness measure max|ζ|/l, l the free-surface breadth along the motion"
  tests: [tests/tank/test_validity.py, tests/io/test_validity.py]
- name: validity-depth-ratio
  file: slosh_cli/tank/validity.py
  original: "r = h / b if b > 0 else math.inf"
  replacement: "r = b / h if b > 0 else math.inf"
  physics: "the depth ratio h/l of the depth bands (shallow < 0.1 ≤ intermediate < 0.24; critical 0.3374)"
  tests: [tests/tank/test_validity.py, tests/io/test_validity.py]
- name: validity-breadth-along-motion
  file: slosh_cli/tank/validity.py
  original: 'return (lx, "x") if qx >= qy else (ly, "y")'
  replacement: 'return (lx, "x") if qx <= qy else (ly, "y")'
  physics: "the breadth in the direction of the motion: the tank axis of the larger base shear"
  tests: [tests/tank/test_validity.py, tests/io/test_validity.py]
- name: statistics-significant-amplitude
  file: slosh_cli/io/summary.py
  original: '"significant_amplitude": 2.0 * std,'
  replacement: '"significant_amplitude": 4.0 * std,'
  physics: "the significant single amplitude 2σ (DNV-RP-C205 §3.5), half the double amplitude 4σ"
  tests: [tests/io/test_summary.py, tests/sweep/test_statistics.py]

# ------------------------------------------------------------------ terms seen only by consistency tests before (issue 22)
- name: norsok-speed-exponent
  file: slosh_cli/environment/wind.py
  original: "(z / 10.0) ** (2.0 / 3.0) * (u10 / 10.0) ** -0.75"
  replacement: "(z / 10.0) ** (2.0 / 3.0) * (u10 / 10.0) ** -0.70"
  physics: "speed exponent −3/4 of the NORSOK N-003 reduced frequency f̃ (the gust spectrum's peak moves with U₀^0.75)"
  tests: [tests/environment/test_wind.py]
- name: frequency-response-damping-sign
  file: slosh_cli/vessel/dynamics.py
  original: "H = -(w3**2) * (p.M_RB + A) + 1j * w3 * (B + p.B_v + p.D_L) + p.G"
  replacement: "H = -(w3**2) * (p.M_RB + A) - 1j * w3 * (B + p.B_v + p.D_L) + p.G"
  physics: "sign of iωB in the linear RAO (e^{+iωt}): the response lags the force below resonance"
  tests: [tests/vessel/test_dynamics.py]
- name: frozen-mass-central-moments
  file: slosh_cli/tank/interface.py
  original: "J = rho * (m2 - V * np.outer(cg_mesh, cg_mesh))"
  replacement: "J = rho * (m2 + V * np.outer(cg_mesh, cg_mesh))"
  physics: "central second moments of the FE model's frozen liquid (parallel-axis theorem, Fossen 2011 eq. 3.37)"
  tests: [tests/tank/test_interface.py]
- name: coriolis-surge-row
  file: slosh_cli/vessel/dynamics.py
  original: "return np.concatenate([np.cross(v2, a1), np.cross(v1, a1) + np.cross(v2, a2)])"
  replacement: "return np.concatenate([np.cross(a1, v2), np.cross(v1, a1) + np.cross(v2, a2)])"
  physics: "the translational rows ω × (M11 v + M12 ω) of C(ν)ν (Fossen 2011 Theorem 3.2): no work, m(qw − rv) in surge"
  tests: [tests/vessel/test_dynamics.py]
- name: coriolis-munk-moment
  file: slosh_cli/vessel/dynamics.py
  original: "return np.concatenate([np.cross(v2, a1), np.cross(v1, a1) + np.cross(v2, a2)])"
  replacement: "return np.concatenate([np.cross(v2, a1), np.cross(v2, a2)])"
  physics: "v × (M11 v) in the rotational rows of C(ν)ν: the Munk moment (m22 − m11) u v (Fossen 2011 eq. 6.46)"
  tests: [tests/vessel/test_dynamics.py]
- name: newman-drift-coefficient-sign
  file: slosh_cli/vessel/dynamics.py
  original: "q = np.sign(D) * p"
  replacement: "q = p"
  physics: "the sign of each drift coefficient in Newman's P Q* (mean Σ a_j² D_j with mixed-sign D, Faltinsen 1990 §5.6)"
  tests: [tests/vessel/test_wave_loads.py]
- name: particle-acceleration-pitch-lever
  file: slosh_cli/tank/response.py
  original: "out[..., 0] = -dp_dx / rho - (a[..., 0] + al[..., 1] * h - al[..., 2] * y)"
  replacement: "out[..., 0] = -dp_dx / rho - (a[..., 0] - al[..., 1] * h - al[..., 2] * y)"
  physics: "the lever α_y h of a pitch acceleration at the free surface in Euler's particle acceleration (paper §2.6)"
  tests: ["tests/tank/test_response.py::test_surface_particles_do_not_cross_the_wall_under_roll_and_pitch"]
- name: particle-acceleration-roll-lever
  file: slosh_cli/tank/response.py
  original: "out[..., 1] = -dp_dy / rho - (a[..., 1] + al[..., 2] * x - al[..., 0] * h)"
  replacement: "out[..., 1] = -dp_dy / rho - (a[..., 1] + al[..., 2] * x + al[..., 0] * h)"
  physics: "the lever −α_x h of a roll acceleration at the free surface in Euler's particle acceleration (paper §2.6)"
  tests: ["tests/tank/test_response.py::test_surface_particles_do_not_cross_the_wall_under_roll_and_pitch"]

# ------------------------------------------------------------------ DP capability (issue 26)
- name: capability-drift-factor
  file: slosh_cli/vessel/capability.py
  original: "return 2.0 * np.trapezoid(S[:, None] * D, w, axis=0)"
  replacement: "return 1.0 * np.trapezoid(S[:, None] * D, w, axis=0)"
  physics: "the factor 2 of the mean drift 2∫S(ω)D(ω)dω of a sea (a_j² = 2 S Δω; Faltinsen 1990 §5.6)"
  tests: [tests/vessel/test_capability.py]
- name: capability-drift-sign
  file: slosh_cli/vessel/capability.py
  original: "return 2.0 * np.trapezoid(S[:, None] * D, w, axis=0)"
  replacement: "return -2.0 * np.trapezoid(S[:, None] * D, w, axis=0)"
  physics: "the sign of the mean drift load in the static balance"
  tests: [tests/vessel/test_capability.py]
- name: free-surface-gm-loss-axis
  file: slosh_cli/models/stability.py
  original: "\"gm_loss_t\": rho * i_t / delta,"
  replacement: "\"gm_loss_t\": rho * i_l / delta,"
  physics: "the transverse free-surface GM loss rho_l i_T / Delta uses the moment about the tank's x axis (Biran & Lopez-Pulido 2014 §6.4)"
  tests: ["tests/cli/test_modes_cli.py::test_modes_with_a_vessel_gives_the_free_surface_gm_loss"]
- name: mooring-stiffness-in-restoring
  file: slosh_cli/models/vessel.py
  original: "return dataclasses.replace(p, G=p.G + K, B_v=p.B_v + D)"
  replacement: "return dataclasses.replace(p, G=p.G - K, B_v=p.B_v + D)"
  physics: "the mooring's restoring -K eta (Faltinsen 1990 ch. 8) enters the ship's restoring G with its sign"
  tests: [tests/models/test_vessel.py]
- name: mooring-damping-sign
  file: slosh_cli/models/vessel.py
  original: "return dataclasses.replace(p, G=p.G + K, B_v=p.B_v + D)"
  replacement: "return dataclasses.replace(p, G=p.G + K, B_v=p.B_v - D)"
  physics: "the mooring's linear damping -D nu adds to the ship's damping"
  tests: [tests/models/test_vessel.py]
- name: mooring-period-stiffness
  file: slosh_cli/vessel/mooring.py
  original: "return m * w**2, 2.0 * z * m * w"
  replacement: "return m * w, 2.0 * z * m * w"
  physics: "a natural period's stiffness k = (m + A) omega_n^2 (the single-DOF oscillator)"
  tests: [tests/models/test_vessel.py]
- name: mooring-period-damping
  file: slosh_cli/vessel/mooring.py
  original: "return m * w**2, 2.0 * z * m * w"
  replacement: "return m * w**2, z * m * w"
  physics: "a damping ratio's damping c = 2 zeta (m + A) omega_n"
  tests: [tests/models/test_vessel.py]
- name: heading-warning-wrap
  file: slosh_cli/models/vessel.py
  original: "dev = np.angle(np.exp(1j * (psi - psi0)))"
  replacement: "dev = psi - psi0"
  physics: "the heading excursion is an angle wrapped to (-pi, pi]: a full turn is no excursion"
  tests: [tests/models/test_vessel.py]
- name: point-acceleration-centripetal
  file: slosh_cli/vessel/points.py
  original: "a_p = vd + np.cross(w, v) + np.cross(wd, r) + np.cross(w, np.cross(w, r))"
  replacement: "a_p = vd + np.cross(w, v) + np.cross(wd, r) - np.cross(w, np.cross(w, r))"
  physics: "the centripetal term omega x (omega x r) of a point's acceleration (Fossen 2011 §3.1)"
  tests: [tests/vessel/test_points.py]
- name: point-acceleration-euler
  file: slosh_cli/vessel/points.py
  original: "a_p = vd + np.cross(w, v) + np.cross(wd, r) + np.cross(w, np.cross(w, r))"
  replacement: "a_p = vd + np.cross(w, v) + np.cross(r, wd) + np.cross(w, np.cross(w, r))"
  physics: "the angular-acceleration lever omega_dot x r of a point's acceleration"
  tests: [tests/vessel/test_points.py]
- name: point-lateral-gravity
  file: slosh_cli/vessel/points.py
  original: "\"lateral_acceleration\": a_p[..., 1] - g * np.cos(theta) * np.sin(phi),"
  replacement: "\"lateral_acceleration\": a_p[..., 1] + g * np.cos(theta) * np.sin(phi),"
  physics: "the lateral specific force a_y - g_b,y with g_b = R^T [0, 0, g] (Fossen 2011 eq. 4.6 form)"
  tests: [tests/vessel/test_points.py]
- name: point-rao-acceleration
  file: slosh_cli/vessel/points.py
  original: "acc = -(w**2) * xi"
  replacement: "acc = (w**2) * xi"
  physics: "the acceleration RAO -omega^2 xi_P of e^{+i omega t} motion"
  tests: [tests/vessel/test_points.py]
# ------------------------------------------------------------------ sloshing damping, rao statistics (issue 22)
- name: damping-stokes-layer-factor
  file: slosh_cli/tank/damping.py
  original: "    z = np.sqrt(nu / (2 * om)) * wet / (2 * np.where(vol > 0, vol, 1.0))"
  replacement: "    z = np.sqrt(nu / om) * wet / (2 * np.where(vol > 0, vol, 1.0))"
  physics: "the Stokes-layer dissipation ½ρU²√(νω/2) per wetted area: ζ = √(ν/2ω) ∮|u_t|²/(2∫|u|²) (Case & Parkinson 1957)"
  tests: [tests/tank/test_damping.py]
- name: damping-box-end-walls
  file: slosh_cli/tank/damping.py
  original: "2 * (b * b * sy * IC + ks * ks * cy * IS)"
  replacement: "(b * b * sy * IC + ks * ks * cy * IS)"
  physics: "the two end walls x = 0, L of a box in its wetted dissipation (Keulegan 1959)"
  tests: [tests/tank/test_damping.py]
- name: damping-cylinder-wall
  file: slosh_cli/tank/damping.py
  original: "(np.pi * m * m / (R * R) * IC + cm * k * k * IS)"
  replacement: "(np.pi * m * m / (R * R) * IS + cm * k * k * IS)"
  physics: "the azimuthal slip u_θ = (m/R) J_m cosh k(z+h) on a cylinder's wall (Case & Parkinson 1957)"
  tests: [tests/tank/test_damping.py]
- name: spectral-response-spectrum-square
  file: slosh_cli/runs/spectral.py
  original: "Sx += w_ * np.abs(at_heading(result.heading, X, b)) ** 2 * S[:, None]"
  replacement: "Sx += w_ * np.abs(at_heading(result.heading, X, b)) * S[:, None]"
  physics: "the response spectrum |RAO|² S (Ochi 1998 §8), not |RAO| S"
  tests: [tests/runs/test_spectral.py]
- name: spectral-tz-second-moment
  file: slosh_cli/runs/spectral.py
  original: "return rayleigh_statistics(*moments(w, Sx), T)"
  replacement: "return rayleigh_statistics(*moments(w, Sx, (0, 1)), T)"
  physics: "T_z = 2π√(m₀/m₂), the second moment (Rice; DNV-RP-C205 §3.5.11)"
  tests: [tests/runs/test_spectral.py]
- name: spectral-significant-single-amplitude
  file: slosh_cli/runs/spectral.py
  original: "\"significant_amplitude\": 2 * sig"
  replacement: "\"significant_amplitude\": 4 * sig"
  physics: "the significant single amplitude 2σ (ITTC), beside the double amplitude 4σ"
  tests: [tests/runs/test_spectral.py]
- name: spectral-pole-refinement
  file: slosh_cli/runs/spectral.py
  original: "            parts.append(wp * (1.0 - d))"
  replacement: "            parts.append(wp * (1.0 - 0.0 * d))"
  physics: "the quadrature points below each lightly damped pole (grid-independent moments)"
  tests: [tests/runs/test_spectral.py]
- name: rao-sloshing-mass
  file: slosh_cli/runs/frequency.py
  original: "m = np.abs(L.T * Gs) / mm.omega2[live][:, None]"
  replacement: "m = np.abs(L.T * Gs) / np.sqrt(mm.omega2[live])[:, None]"
  physics: "a mode's sloshing mass |L Γ| / λ (Graham & Rodriguez 1952): how far slosh rao's default range reaches"
  tests: ["tests/runs/test_frequency.py::test_sloshing_masses_of_a_box_are_graham_rodriguez"]
# ------------------------------------------------------------------ mixed linear and nonlinear tanks
- name: mix-linear-inertia-dropped
  file: slosh_cli/kernels/nonlinear_coupled.py
  original: "return Ma + linear.M_a, Mx + linear.M_x, t0 + linear.predict(col)"
  replacement: "return Ma, Mx + linear.M_x, t0 + linear.predict(col)"
  physics: "the linear tanks' step inertia M_a in the nonlinear step's 6 × 6 closure (docs/coupling.md §3, docs/nonlinear.md §13)"
  tests: ["tests/kernels/test_nonlinear_coupled.py::test_energy_of_an_undamped_mix_of_linear_and_nonlinear_tanks_is_kept_to_second_order"]
- name: mix-linear-closure-doubled
  file: slosh_cli/kernels/nonlinear_coupled.py
  original: "return Ma + linear.M_a, Mx + linear.M_x, t0 + linear.predict(col)"
  replacement: "return Ma + 2.0 * linear.M_a, Mx + 2.0 * linear.M_x, t0 + 2.0 * linear.predict(col)"
  physics: "the linear tanks' closure τ_T = τ0 + M_a ν̇ + M_x x counted once in a mix (docs/nonlinear.md §13)"
  tests: ["tests/kernels/test_nonlinear_coupled.py::test_energy_of_an_undamped_mix_of_linear_and_nonlinear_tanks_is_kept_to_second_order"]
- name: mix-linear-predictor-load-dropped
  file: slosh_cli/kernels/nonlinear_coupled.py
  original: "return Ma + linear.M_a, Mx + linear.M_x, t0 + linear.predict(col)"
  replacement: "return Ma + linear.M_a, Mx + linear.M_x, t0"
  physics: "the linear tanks' load of their Newmark predictors τ0 in a mix (docs/coupling.md §3)"
  tests: ["tests/kernels/test_nonlinear_coupled.py::test_energy_of_an_undamped_mix_of_linear_and_nonlinear_tanks_is_kept_to_second_order"]
- name: mix-compiled-closure-matrix-doubled
  file: slosh_cli/kernels/nonlinear_coupled.py
  original: "            s -= KLc[i, j]"
  replacement: "            s -= 2.0 * KLc[i, j]"
  physics: "the linear tanks' constant part K_lin = M_a (A₆ Q_τ + M⁻¹) + M_x Q_τ of the compiled step's 6 × 6 matrix (docs/coupling.md §3)"
  tests: ["tests/runs/test_coupled_nonlinear.py::test_consistency_mixed_tanks_small_amplitude_against_the_all_linear_case", "tests/kernels/test_nonlinear_coupled.py::test_consistency_compiled_mix_against_numpy_in_waves_wind_and_current"]
- name: mix-compiled-predictor-load-doubled
  file: slosh_cli/kernels/nonlinear_coupled.py
  original: "                        t0[i] += s\n"
  replacement: "                        t0[i] += 2.0 * s\n"
  physics: "the linear tanks' predictor load τ0 = Σ T_b (W0 η* + W1 η̇*) in the compiled step's right-hand side"
  tests: ["tests/runs/test_coupled_nonlinear.py::test_consistency_mixed_tanks_small_amplitude_against_the_all_linear_case", "tests/kernels/test_nonlinear_coupled.py::test_consistency_compiled_mix_against_numpy_in_waves_wind_and_current"]
- name: mix-compiled-rhs-state-sign
  file: slosh_cli/kernels/nonlinear_coupled.py
  original: "            s += LcL[i, j] * xc[j]"
  replacement: "            s -= LcL[i, j] * xc[j]"
  physics: "the linear tanks' L_c = M_a A₆ + M_x on the linear predictor in the compiled step's right-hand side"
  tests: ["tests/runs/test_coupled_nonlinear.py::test_consistency_mixed_tanks_small_amplitude_against_the_all_linear_case", "tests/kernels/test_nonlinear_coupled.py::test_consistency_compiled_mix_against_numpy_in_waves_wind_and_current"]

# ------------------------------------------------------------------ memory radiation (issue 25)
- name: memory-fit-not-passive
  file: slosh_cli/vessel/memory.py
  original: "    if passive and fitted:"
  replacement: "    if False and fitted:"
  physics: "passivity of the radiation force: Re K̂(iω) ⪰ 0 (Ogilvie 1964; Perez & Fossen 2008 §4)"
  tests: [tests/vessel/test_memory.py]
- name: memory-compiled-states-response
  file: slosh_cli/kernels/compiled.py
  original: "xm[j] = zc[j] - val[j] * y"
  replacement: "xm[j] = zc[j] + val[j] * y"
  physics: "the fluid-memory states' response to the ship's velocity, x_m' = z − D⁻¹F y_s, in the compiled trapezoidal step (Cummins 1962; Perez & Fossen 2008)"
  tests: ["tests/kernels/test_compiled.py::test_consistency_compiled_loop_equals_the_numpy_loop"]
- name: wf-hold-damping-sign
  file: slosh_cli/vessel/dynamics.py
  original: "H[i, 6 + i] = 2.0 * WF_HOLD_ZETA * WF_HOLD_OMEGA * M[i, i]"
  replacement: "H[i, 6 + i] = -2.0 * WF_HOLD_ZETA * WF_HOLD_OMEGA * M[i, i]"
  physics: "sign of the WF run's hold damping 2 ζ_h ω_h (m + A∞) with memory radiation (docs/vessel.md, LF and WF)"
  tests: [tests/runs/test_ship_vessel.py]
- name: wf-hold-spring-sign
  file: slosh_cli/vessel/dynamics.py
  original: "H[i, i] = M[i, i] * WF_HOLD_OMEGA**2"
  replacement: "H[i, i] = -M[i, i] * WF_HOLD_OMEGA**2"
  physics: "sign of the WF run's hold spring (m + A∞) ω_h² with memory radiation (docs/vessel.md, LF and WF)"
  tests: [tests/runs/test_ship_vessel.py]
- name: jonswap-normaliser-sign
  file: slosh_cli/environment/spectra.py
  original: "1.0 - 0.287 * math.log(gamma)"
  replacement: "1.0 + 0.287 * math.log(gamma)"
  physics: "JONSWAP normalising factor A_γ = 1 − 0.287 ln γ (DNV-RP-C205 §3.5.5): 4√m0 = Hs"
  tests: [tests/environment/test_spectra.py, tests/environment/test_waves.py]
- name: jonswap-sigma-below-peak
  file: slosh_cli/environment/spectra.py
  original: "SIGMA_BELOW = 0.07"
  replacement: "SIGMA_BELOW = 0.09"
  physics: "JONSWAP spectral width σ = 0.07 below the peak frequency, 0.09 above"
  tests: [tests/environment/test_spectra.py, tests/environment/test_waves.py]
- name: jonswap-peak-exponent-square
  file: slosh_cli/environment/spectra.py
  original: "((w - wp) / (sigma * wp)) ** 2"
  replacement: "((w - wp) / (sigma * wp)) ** 1"
  physics: "JONSWAP peak enhancement γ^exp(−(ω − ω_p)² / (2σ²ω_p²))"
  tests: [tests/environment/test_spectra.py, tests/environment/test_waves.py]
- name: pierson-moskowitz-hs-square
  file: slosh_cli/environment/spectra.py
  original: "5.0 / 16.0 * hs**2"
  replacement: "5.0 / 16.0 * hs"
  physics: "Pierson–Moskowitz level 5/16 Hs² ω_p⁴ ω⁻⁵: the spectrum scales with Hs²"
  tests: [tests/environment/test_spectra.py, tests/environment/test_waves.py]
- name: pierson-moskowitz-shape-exponent
  file: slosh_cli/environment/spectra.py
  original: "np.exp(-1.25 * x**-4)"
  replacement: "np.exp(-1.25 * x**-5)"
  physics: "Pierson–Moskowitz shape exp(−5/4 (ω/ω_p)⁻⁴)"
  tests: [tests/environment/test_spectra.py, tests/environment/test_waves.py]
- name: dnv-gamma-slope
  file: slosh_cli/environment/spectra.py
  original: "math.exp(5.75 - 1.15 * r)"
  replacement: "math.exp(5.75 - 1.25 * r)"
  physics: "DNV-RP-C205 §3.5.5 peak factor γ = exp(5.75 − 1.15 Tp/√Hs) between 3.6 and 5"
  tests: [tests/environment/test_spectra.py]
- name: cos2s-normalisation
  file: slosh_cli/environment/spectra.py
  original: "math.lgamma(s + 1.0) - math.lgamma(s + 0.5)"
  replacement: "math.lgamma(s + 1.0) - math.lgamma(s + 1.5)"
  physics: "cos-2s spreading Γ(s + 1) / (2√π Γ(s + ½)): ∫ D dθ = 1 (Longuet-Higgins 1963)"
  tests: [tests/environment/test_spectra.py]
- name: cos2s-exponent
  file: slosh_cli/environment/spectra.py
  original: "np.abs(np.cos(0.5 * th)) ** (2.0 * s)"
  replacement: "np.abs(np.cos(0.5 * th)) ** s"
  physics: "cos-2s spreading shape cos^{2s}(θ/2)"
  tests: [tests/environment/test_spectra.py]
- name: cosn-normalisation
  file: slosh_cli/environment/spectra.py
  original: "math.lgamma(1.0 + 0.5 * n) - math.lgamma(0.5 + 0.5 * n)"
  replacement: "math.lgamma(1.0 + 0.5 * n) - math.lgamma(1.5 + 0.5 * n)"
  physics: "cosⁿ spreading Γ(1 + n/2) / (√π Γ(½ + n/2)) (DNV-RP-C205 §3.5.8): ∫ D dθ = 1"
  tests: [tests/environment/test_spectra.py]

# ------------------------------------------------------------------ wave kinematics, frames, statistics, Gauss-Markov, Newmark (2026-12-24)
- name: dispersion-depth-term
  file: slosh_cli/environment/waves.py
  original: f = g * k * th - w**2
  replacement: f = g * k - w**2
  physics: "finite-depth dispersion ω² = g k tanh(k h) (Faltinsen 1990, ch. 2)"
  tests: [tests/environment/test_waves.py]
- name: wave-phase-direction-sign
  file: slosh_cli/environment/waves.py
  original: kx = self.k * (x * np.cos(self.direction) + y * np.sin(self.direction))
  replacement: kx = self.k * (x * np.cos(self.direction) - y * np.sin(self.direction))
  physics: 'wave phase k (x cos β + y sin β), NED: the direction the waves travel to'
  tests: [tests/environment/test_waves.py]
- name: hs-of-variance
  file: slosh_cli/environment/waves.py
  original: return 4.0 * math.sqrt(self.variance)
  replacement: return 2.0 * math.sqrt(self.variance)
  physics: "Hs = 4 √m0 of the realised components"
  tests: [tests/environment/test_waves.py]
- name: rotation-yaw-sign
  file: slosh_cli/vessel/kinematics.py
  original: np.stack([sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf], -1)
  replacement: np.stack([-sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf], -1)
  physics: 'R_b^n(Θ) row 2, column 1: sin ψ cos θ (Fossen 2011 eq. 2.18)'
  tests: [tests/vessel/test_kinematics.py]
- name: rotation-pitch-sign
  file: slosh_cli/vessel/kinematics.py
  original: np.stack([-st, ct * sf, ct * cf], -1)
  replacement: np.stack([st, ct * sf, ct * cf], -1)
  physics: 'R_b^n(Θ) row 3, column 1: −sin θ (Fossen 2011 eq. 2.18)'
  tests: [tests/vessel/test_kinematics.py]
- name: angular-transform-yaw-row
  file: slosh_cli/vessel/kinematics.py
  original: np.stack([zero, sf / ct, cf / ct], -1)
  replacement: np.stack([zero, sf * ct, cf / ct], -1)
  physics: 'T_Θ row 3: ψ̇ = (sin φ q + cos φ r)/cos θ (Fossen 2011 eq. 2.28)'
  tests: [tests/vessel/test_kinematics.py]
- name: angular-transform-pitch-row
  file: slosh_cli/vessel/kinematics.py
  original: np.stack([zero, cf, -sf], -1)
  replacement: np.stack([zero, cf, sf], -1)
  physics: 'T_Θ row 2: θ̇ = cos φ q − sin φ r (Fossen 2011 eq. 2.28)'
  tests: [tests/vessel/test_kinematics.py]
- name: mpm-two-ln
  file: slosh_cli/io/summary.py
  original: return np.abs(mean) + std * np.sqrt(2.0 * np.log(np.maximum(n, 1.0)))
  replacement: return np.abs(mean) + std * np.sqrt(1.0 * np.log(np.maximum(n, 1.0)))
  physics: "most probable maximum |μ| + σ √(2 ln(T/T_z)) (Ochi 1998 §8)"
  tests: [tests/io/test_summary.py]
- name: tz-two-pi
  file: slosh_cli/io/summary.py
  original: tz = np.where(m2 > 0, 2.0 * math.pi * std / np.sqrt(np.where(m2 > 0, m2, 1.0)), np.inf)
  replacement: tz = np.where(m2 > 0, math.pi * std / np.sqrt(np.where(m2 > 0, m2, 1.0)), np.inf)
  physics: "zero-up-crossing period T_z = 2π √(m0/m2) (Rice)"
  tests: [tests/io/test_summary.py]
- name: rms-mean-term
  file: slosh_cli/io/summary.py
  original: '"rms": np.sqrt(mean**2 + std**2),'
  replacement: '"rms": np.sqrt(std**2),'
  physics: "RMS √(μ² + σ²): the mean counts"
  tests: [tests/sweep/test_statistics.py]
- name: gauss-markov-kick-variance
  file: slosh_cli/environment/gauss_markov.py
  original: kick = sigma * math.sqrt(1.0 - phi * phi) * rng
  replacement: kick = sigma * math.sqrt(1.0 - phi) * rng
  physics: 'first-order Gauss-Markov process: kick σ √(1 − φ²) keeps the stationary variance σ²'
  tests: [tests/environment/test_current.py]
- name: gauss-markov-decay
  file: slosh_cli/environment/gauss_markov.py
  original: phi = math.exp(-dt / time_constant)
  replacement: phi = math.exp(-2.0 * dt / time_constant)
  physics: "Gauss-Markov decay φ = exp(−Δt/τ) per step (Fossen 2011 §8.3)"
  tests: [tests/environment/test_current.py]
- name: newmark-beta
  file: slosh_cli/kernels/direct_newmark.py
  original: BETA = 0.25
  replacement: BETA = 0.3
  physics: "Newmark average acceleration β = 1/4 (unconditionally stable, no period error beyond second order)"
  tests: [tests/kernels/test_direct_newmark.py, tests/kernels/test_modal_newmark.py]
- name: double-amplitude-4sigma
  file: slosh_cli/io/summary.py
  original: '"double_amplitude": 4.0 * std,'
  replacement: '"double_amplitude": 2.0 * std,'
  physics: "the significant double amplitude 4σ (DNV-RP-C205 §3.5)"
  tests: [tests/sweep/test_statistics.py, tests/io/test_summary.py]
- name: significant-4sigma
  file: slosh_cli/io/summary.py
  original: '"significant": 4.0 * std,'
  replacement: '"significant": 2.0 * std,'
  physics: "the significant value 4σ (ITTC), the statistic the sweep's summary names 'significant'"
  tests: [tests/sweep/test_statistics.py, tests/io/test_summary.py]
- name: box-transverse-moment
  file: slosh_cli/geometry/__init__.py
  original: "i_t=L * b**3 / 12.0,"
  replacement: "i_t=L * b**3 / 6.0,"
  physics: "free-surface transverse second moment i_t = L b³/12 of a rectangular tank (the GM loss ρ i_t/Δ)"
  tests: [tests/geometry/test_shapes.py]
- name: box-longitudinal-moment
  file: slosh_cli/geometry/__init__.py
  original: "i_l=b * L**3 / 12.0,"
  replacement: "i_l=b * L**2 / 12.0,"
  physics: "free-surface longitudinal second moment i_l = b L³/12 of a rectangular tank"
  tests: [tests/geometry/test_shapes.py]
- name: circle-second-moment
  file: slosh_cli/geometry/__init__.py
  original: "i = np.pi * a**4 / 4.0"
  replacement: "i = np.pi * a**4 / 2.0"
  physics: "second moment π a⁴/4 of a circular free surface"
  tests: [tests/geometry/test_shapes.py]
- name: revolution-simpson-volume
  file: slosh_cli/geometry/revolution.py
  original: "vol = np.pi * np.sum(w * (r2[0] + 4 * r2[1] + r2[2]))"
  replacement: "vol = np.pi * np.sum(w * (r2[0] + 2 * r2[1] + r2[2]))"
  physics: "liquid volume of a tank of revolution, π ∫ r² dz by Simpson's rule (weights 1, 4, 1)"
  tests: [tests/geometry/test_shapes.py]
- name: revolution-simpson-moment
  file: slosh_cli/geometry/revolution.py
  original: "mom = np.pi * np.sum(w * (z0 * r2[0] + 4 * zm * r2[1] + z1 * r2[2]))"
  replacement: "mom = np.pi * np.sum(w * (z0 * r2[0] + 4 * zm * r2[1] + z0 * r2[2]))"
  physics: "vertical moment π ∫ z r² dz of a tank of revolution (the liquid's centre of gravity)"
  tests: [tests/geometry/test_shapes.py]
- name: circle-segment-moment
  file: slosh_cli/geometry/section.py
  original: "return -(2.0 / 3.0) * (R * R - x * x) ** 1.5"
  replacement: "return -(1.0 / 3.0) * (R * R - x * x) ** 1.5"
  physics: "first moment ∫ y dA = −(2/3)(R² − x²)^{3/2} of a circular segment (the horizontal cylinder's centre of gravity)"
  tests: [tests/geometry/test_shapes.py]
# ------------------------------------------------------------------ the uncoupled reference
- name: uncoupled-reference-without-the-liquids
  file: slosh_cli/runs/coupled.py
  original: "self.setup = dataclasses.replace(setup, p=setup.p_frozen, runs=[], tanks=None,"
  replacement: "self.setup = dataclasses.replace(setup, p=setup.p, runs=[], tanks=None,"
  physics: "the uncoupled reference's ship carries its liquids frozen (their rigid mass, Fossen 2011 eq. 3.44; /vessel_uncoupled), not the ship the coupled march adds the tanks to"
  tests: ["tests/runs/test_coupled.py::test_consistency_the_uncoupled_reference_beside_the_march_equals_it_after"]
- name: uncoupled-reference-without-the-drift
  file: slosh_cli/runs/coupled.py
  original: "sink=self._sink, dp_histories=False, environment=self.environment,"
  replacement: "sink=self._sink, dp_histories=False, environment={**self.environment, \"tau_wave2\": 0 * self.environment[\"tau_wave2\"]},"
  physics: "the uncoupled reference meets the coupled march's sea, its second-order (Newman) drift loads included (Faltinsen 1990 ch. 5; the loads shared, docs/performance.md)"
  tests: ["tests/runs/test_coupled.py::test_the_uncoupled_reference_shares_the_seas_loads_and_is_the_frozen_ship"]
