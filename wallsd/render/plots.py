"""Matplotlib line plots of runs: traces in time (`plot_trace`) and profiles across the gap
(`plot_profile`), saved straight to a file. matplotlib is imported lazily; it is the optional
extra ``wallsd[plot]``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import SceneError, WallsdError


def new_figure(figsize):
    """A matplotlib Figure of ``figsize`` (inches) without a GUI backend; a WallsdError saying
    how to install matplotlib (``wallsd[plot]``) when it is missing."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise WallsdError("plotting needs matplotlib, which is not installed: pip install wallsd[plot] "
                          "(or pip install matplotlib)") from None
    return Figure(figsize=figsize, layout="constrained")


def _columns(values, n: int, what: str) -> np.ndarray:
    v = np.asarray(values, float)
    if v.ndim == 1:
        v = v[:, None]
    if v.ndim != 2 or v.shape[0] != n:
        raise SceneError(f"{what}: expected shape ({n},) or ({n}, k) to match the {n} abscissae, got {np.shape(values)}")
    return v


def _labels(labels, k: int):
    if labels is None:
        return [None] * k
    labels = [labels] if isinstance(labels, str) else list(labels)
    if len(labels) != k:
        raise SceneError(f"labels: {len(labels)} labels for {k} curves")
    return labels


def plot_trace(times, values, path, *, labels=None, xlabel: str = "time", ylabel: str = "", title: str | None = None,
               logy: bool = False, logx: bool = False, errors=None, band: bool = False, marker: str | None = None,
               vline: float | None = None, figsize=(6.4, 4.0), dpi: int = 120) -> Path:
    """Line plot of one or more quantities against time (or any abscissa), saved to ``path``
    (format from the extension, e.g. .png, .pdf, .svg).

    Parameters
    ----------
    times : (T,)
    values : (T,) or (T, k), one curve per column
    labels : None, a string or k strings (legend)
    errors : None or the same shape as ``values``: error bars (or, with ``band``, a shaded band
        of +- errors); NaN errors are drawn as none
    logx, logy : logarithmic axes; marker : matplotlib marker of the points; vline : an abscissa
        marked by a vertical line
    """
    t = np.asarray(times, float).ravel()
    v = _columns(values, len(t), "values")
    e = None if errors is None else np.nan_to_num(_columns(errors, len(t), "errors"))
    fig = new_figure(figsize)
    ax = fig.add_subplot()
    for k, (col, lab) in enumerate(zip(v.T, _labels(labels, v.shape[1]))):
        if e is None:
            ax.plot(t, col, label=lab, marker=marker)
        elif band:
            line, = ax.plot(t, col, label=lab, marker=marker)
            ax.fill_between(t, col - e[:, k], col + e[:, k], color=line.get_color(), alpha=0.25)
        else:
            ax.errorbar(t, col, yerr=e[:, k], label=lab, marker=marker or "o", capsize=3)
    if vline is not None:
        ax.axvline(float(vline), color="k", lw=0.8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    if title:
        ax.set_title(title)
    if labels is not None:
        ax.legend()
    ax.grid(True, alpha=0.3)
    path = Path(path)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    return path


def plot_profile(y, values, path, *, height: float | None = None, labels=None, xlabel: str = "u_x",
                 ylabel: str = "y", title: str | None = None, marker: str = "o", reference=None,
                 figsize=(4.8, 5.0), dpi: int = 120) -> Path:
    """A profile across the gap: ``values`` on the horizontal axis against the wall-normal
    coordinate ``y`` on the vertical one, saved to ``path``.

    Parameters
    ----------
    y : (B,) [length], e.g. bin centres
    values : (B,) or (B, k), one profile per column (NaN where a bin is empty)
    height : H; draws the walls y = 0 and y = H as horizontal lines
    reference : optional callable y -> value (e.g. the Couette profile), drawn dashed
    """
    yy = np.asarray(y, float).ravel()
    v = _columns(values, len(yy), "values")
    fig = new_figure(figsize)
    ax = fig.add_subplot()
    for col, lab in zip(v.T, _labels(labels, v.shape[1])):
        ax.plot(col, yy, marker=marker, label=lab)
    if reference is not None:
        top = height if height is not None else float(np.nanmax(yy))
        bot = 0.0 if height is not None else float(np.nanmin(yy))
        ys = np.linspace(bot, top, 101)
        ax.plot([reference(q) for q in ys], ys, "k--", lw=1, label="reference")
    if height is not None:
        for yw in (0.0, float(height)):
            ax.axhline(yw, color="0.3", lw=2)
        ax.set_ylim(-0.03 * height, 1.03 * height)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    if labels is not None or reference is not None:
        ax.legend()
    ax.grid(True, alpha=0.3)
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    return path
