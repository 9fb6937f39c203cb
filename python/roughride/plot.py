"""roughride.plot: matplotlib figures of roughride's results (docs/figures.md).

Every function returns a :class:`matplotlib.figure.Figure` built directly
(no pyplot, no global state: thread-safe and headless) and takes ``title=``.
The numbers all come from the bound library; this module only arranges and
draws them. :func:`save` writes a figure as .png or .svg, atomically.

    import roughride, roughride.plot as rp
    m = roughride.load_model("quarter-car")
    r = roughride.simulate(m, road="iso8608:C", length=300, speed=60)
    rp.save(rp.time_history(r, ["body.az", "susp.travel"]), "run.png")

``python -m roughride.plot INPUT... -o OUT.png --kind KIND`` draws the same
figures from the CLI's output files (``--help``).
"""

from __future__ import annotations

from typing import Optional, Sequence

__all__ = [
    "time_history", "profile_psd", "acceleration_psd", "third_octave", "frf", "densities",
    "rms_vs_speed", "impact_segments", "coherence", "mode_shapes", "road_estimate", "iri_segments",
    "response_fit", "response_fit_psd", "seat_third_octaves", "seat_psds", "tire_load_distribution",
    "worst_segment", "sweep_figures", "sweep_groups", "channel_rms_vs_speed", "save", "main",
]

# The public figures, each from the module that draws it.
from ._plot_base import FIGURE_NAMES, FIGURE_UNITS, ISO8608_CLASSES, save, sci_text, unit_text  # noqa: F401
from ._plot_signals import acceleration_psd, densities, third_octave, time_history  # noqa: F401
from ._plot_modes import mode_shapes  # noqa: F401
from ._plot_infer import iri_segments, response_fit, response_fit_psd, road_estimate  # noqa: F401
from ._plot_sweep import channel_rms_vs_speed, sweep_figures, sweep_groups  # noqa: F401
from ._plot_impact import seat_psds, seat_third_octaves, tire_load_distribution, worst_segment  # noqa: F401


from ._plot_figures import coherence, frf, impact_segments, profile_psd, rms_vs_speed, speed_cases  # noqa: F401


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m roughride.plot``: see ``--help``."""
    from ._plot_cli import main as cli_main
    return cli_main(argv)


if __name__ == "__main__":
    import sys
    sys.exit(main())
