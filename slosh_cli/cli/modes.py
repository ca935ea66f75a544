"""``slosh modes CASE.yaml``: natural sloshing modes and liquid properties of each tank."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from slosh_cli.cli import app
from slosh_cli.config import load_case
from slosh_cli.config.schema import MAX_MODES
from slosh_cli.errors import SloshInputError
from slosh_cli.io.folders import output_folder
from slosh_cli.mesh.estimate import check_case
from slosh_cli.models.stability import free_surface_gm_loss
from slosh_cli.tank.modes import tank_modes
from slosh_cli.tank.tank_model import build_tank

#: What ``slosh modes`` says of a tank without a free surface (a closed tank filled to its top).
NO_FREE_SURFACE = (
    "the tank is full and closed (fill 1, no free surface): it has no sloshing modes, the "
    "liquid moves with the tank as a rigid mass; for a tank without a lid filled to its rim "
    "set geometry.open: true"
)


def _liquid_dict(model) -> dict:
    p = model.properties
    return {
        "mass": model.mass,
        "volume": p.volume,
        "depth": p.depth,
        "cg": list(p.cg),
        "free_surface_area": p.fs_area,
        "i_t": p.i_t,
        "i_l": p.i_l,
        "nodes": int(model.mesh.mesh.p.shape[1]),
        "elements": int(model.mesh.mesh.t.shape[1]),
        "units": {
            "mass": "kg",
            "volume": "m^3",
            "depth": "m",
            "cg": "m (tank axes)",
            "free_surface_area": "m^2",
            "i_t": "m^4",
            "i_l": "m^4",
        },
    }


@app.command()
def modes(
    case: Path = typer.Argument(..., help="case file (YAML)"),
    count: int = typer.Option(10, "--count", "-n", min=1, max=MAX_MODES, help="modes per tank"),
    harmonics: int = typer.Option(
        3, "--harmonics", min=1, help="highest Fourier harmonic (tanks of revolution)"
    ),
    as_json: bool = typer.Option(False, "--json", help="machine-readable output on stdout"),
    plot: Path | None = typer.Option(
        None, "--plot", help="write free-surface mode-shape PNGs here"
    ),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="no progress messages"),
) -> None:
    """Natural sloshing frequencies and mode shapes of each tank, with the liquid's mass, volume,
    centre of gravity and free-surface second moments; with a vessel, each tank's free-surface
    loss of metacentric height ρ_l i / Δ and the total."""
    cfg = load_case(case)
    if not cfg.tanks:
        raise SloshInputError(f"{case}: the case has no tanks")
    # sizes, memory and the mode count checked before any mesh is built (exit 2 at once)
    check_case(cfg, modes=count, harmonics=harmonics + 1)
    if plot is not None:
        plot = output_folder(plot, "--plot")
    console = Console(stderr=as_json, quiet=quiet and not as_json)
    if not console.is_terminal:
        console.width = max(console.width, 120)  # files and pipes: no squeezed columns
    result = {"tanks": []}
    for tank in cfg.tanks:
        with console.status(f"meshing and solving tank {tank.name!r}"):
            model = build_tank(tank, harmonics=tuple(range(harmonics + 1)), modes=count)
            found = tank_modes(model, count)
        free_surface = len(model.mesh.free_surface) > 0
        entry = {
            "name": tank.name,
            "modes": [
                {
                    "omega": m.omega,
                    "frequency": m.frequency,
                    "period": m.period,
                    "harmonic": m.harmonic,
                    "description": m.description,
                }
                for m in found
            ],
            "liquid": _liquid_dict(model),
        }
        if not free_surface:
            entry["note"] = NO_FREE_SURFACE
        result["tanks"].append(entry)
        if plot is not None:
            # deferred: matplotlib loads only when plots are drawn
            from slosh_cli.plots.modes import plot_modes

            for f in plot_modes(model, found, Path(plot)):
                if not as_json:
                    console.print(f"wrote {f}")
        if not as_json:
            _print_tank(console, tank, model, found)
    if cfg.vessel is not None:
        result["free_surface_gm_loss"] = gm = free_surface_gm_loss(cfg)
        if not as_json:
            _print_gm_loss(console, gm)
    if as_json:
        typer.echo(json.dumps(result, indent=2))


def _print_gm_loss(console: Console, gm: dict) -> None:
    """Each tank's free-surface loss of GM and the total (:mod:`slosh_cli.models.stability`)."""
    delta = gm["displacement_kg"] / 1e3
    table = Table(title=f"free-surface effect on the ship (displacement {delta:.1f} t)")
    for col in ("tank", "ρ [kg/m³]", "i_T [m⁴]", "ΔGM_T [m]", "i_L [m⁴]", "ΔGM_L [m]"):
        table.add_column(Text(col), justify="left" if col == "tank" else "right", no_wrap=True)
    for t in gm["tanks"]:
        table.add_row(t["name"], f"{t['density']:.1f}", f"{t['i_t']:.1f}", f"{t['gm_loss_t']:.4f}",
                      f"{t['i_l']:.1f}", f"{t['gm_loss_l']:.4f}")  # fmt: skip
    table.add_row("total", "", "", f"{gm['gm_loss_t']:.4f}", "", f"{gm['gm_loss_l']:.4f}")
    console.print(table)
    console.print(Text(gm["reference"]))


def _print_tank(console: Console, tank, model, found) -> None:
    if len(model.mesh.free_surface) == 0:
        title = f"tank {tank.name!r}: {tank.geometry.type}, fill {tank.fill:g}"
        console.print(Text(f"{title}: {NO_FREE_SURFACE}"))
        if not found:
            _print_liquid(console, model)
            return
        console.print(Text("acoustic modes of the compressible liquid:"))
    table = Table(title=f"tank {tank.name!r}: {tank.geometry.type}, fill {tank.fill:g}")
    for col in ("#", "ω [rad/s]", "f [Hz]", "T [s]", "harmonic", "mode"):
        # headers as plain text: "[rad/s]" would otherwise be read as rich markup and vanish
        table.add_column(Text(col), justify="right" if col != "mode" else "left", no_wrap=True)
    for i, m in enumerate(found, 1):
        table.add_row(
            str(i),
            f"{m.omega:.5f}",
            f"{m.frequency:.5f}",
            f"{m.period:.3f}",
            "-" if m.harmonic is None else str(m.harmonic),
            m.description,
        )
    console.print(table)
    _print_liquid(console, model)


def _print_liquid(console: Console, model) -> None:
    p = model.properties
    console.print(
        f"liquid: mass {model.mass / 1e3:.1f} t, volume {p.volume:.2f} m³, depth {p.depth:.3f} m, "
        f"CG (x, y, z) = ({p.cg[0]:.3f}, {p.cg[1]:.3f}, {p.cg[2]:.3f}) m (tank axes)\n"
        f"free surface: area {p.fs_area:.2f} m², i_T {p.i_t:.1f} m⁴, i_L {p.i_l:.1f} m⁴; "
        f"mesh {model.mesh.mesh.p.shape[1]} nodes, {model.mesh.mesh.t.shape[1]} elements"
    )
