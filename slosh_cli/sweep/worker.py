"""The modules a sweep worker runs cases with, imported once: by the ``forkserver`` process the
local workers are forked from (:func:`slosh_cli.sweep.execution._context`), so that a new
worker starts without importing them again (about 2.5 s on the reference machine)."""

import slosh_cli.config.checks  # noqa: F401
import slosh_cli.coupling.coupled  # noqa: F401
import slosh_cli.coupling.kernels.closed_loop  # noqa: F401
import slosh_cli.coupling.prescribed  # noqa: F401
import slosh_cli.coupling.runner  # noqa: F401
import slosh_cli.coupling.ship_run  # noqa: F401
import slosh_cli.io.summary  # noqa: F401
import slosh_cli.sweep.execution  # noqa: F401
