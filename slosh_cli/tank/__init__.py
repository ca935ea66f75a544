"""The sloshing model of a tank: build (mesh + FE), natural modes, time response."""

from slosh_cli.tank.modes import Mode, tank_modes
from slosh_cli.tank.tank_model import TankModel, build_tank

__all__ = ["Mode", "TankModel", "build_tank", "tank_modes"]
