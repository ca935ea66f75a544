"""Sweeps: many runs of one case over the values of some of its keys and over realisations of
its random sea (``slosh sweep``; docs/sweep.md).

* :mod:`~slosh_cli.sweep.spec` — the axes (``--set``, a sweep file), their points and the
  validated case of every point and seed, named by the hash of its resolved values;
* :mod:`~slosh_cli.sweep.execution` — running the cases on a local process pool or a Dask
  cluster, resuming, failed and lost cases, interrupts;
* :mod:`~slosh_cli.sweep.sweep_summary` — the per-case statistics and their spread over the
  realisations (HDF5, CSV);
* :mod:`~slosh_cli.sweep.compare` — ``slosh compare``: two result files or two sweep folders,
  quantity by quantity, against tolerances.
"""
