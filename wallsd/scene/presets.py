"""Measured presets of the numerical knobs, and what each claims."""

from __future__ import annotations

from .._validate import choice

#: Measured presets of the numerical knobs (benchmarks/report.py; README "Presets"): for each
#: table, the keys a scene gets when it does not set them itself.
PRESETS = {
    "fast": {"walls": {"patch_size": 1.0, "patch_growth": 1.4},
             "numerics": {"far_field_refresh": 0.25}, "run": {"tolerance": 1e-2}},
    "default": {"walls": {"patch_size": 0.5, "patch_growth": 1.3},
                "numerics": {"far_field_refresh": 0.1}, "run": {"tolerance": 1e-3}},
    "accurate": {"walls": {"patch_size": 0.35, "patch_growth": 1.2},
                 "numerics": {"far_field_refresh": 0.0}, "run": {"tolerance": 1e-4}},
}


#: What each preset claims (measured, benchmarks/report.py 2026-12-15; checked by
#: tests/validation/test_presets.py): relative error of the normal mobility of one sphere at
#: mid-channel (H = 10 a, Swan & Brady 2010), of a forced sphere's velocity in a short cell
#: (L = H = 10 a) against 8 explicit images (the image sums are exact since issue 16: the knob
#: ``images`` changes nothing beyond 1e-10, so no preset sets it), and of the mean eta_r over two
#: strain units of a phi_A = 0.4 cell against a converged run.
PRESET_CLAIMS = {
    "fast": {"mid_channel_normal": 1e-3, "images": 1e-10, "eta_r": 1e-2},
    "default": {"mid_channel_normal": 4e-4, "images": 1e-10, "eta_r": 3e-3},
    "accurate": {"mid_channel_normal": 2.5e-4, "images": 1e-10, "eta_r": 1e-3},
}


def apply_preset(d: dict, name: str) -> dict:
    """A copy of the scene dict with the preset's knobs filled in where the scene is silent."""
    choice(name, tuple(PRESETS), "[numerics] preset")
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in d.items()}
    for table, knobs in PRESETS[name].items():
        if table == "walls" and ("walls" not in out or out["walls"].get("bottom_mesh")):
            continue  # no walls, or meshes from files: the patch knobs do not apply
        t = out.setdefault(table, {})
        for k, v in knobs.items():
            t.setdefault(k, v)
    return out
