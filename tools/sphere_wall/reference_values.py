"""Published and formula-sheet reference numbers used by the generator's checks (`generate.py`).

fs = the project formula sheet (design/formulas.md); sources in README.md beside this file.
"""
from __future__ import annotations

#: GCB 1967 I Tables 1 and 2 (fs 4.7): alpha, F*_t, T*_t, F*_r, T*_r as printed
GCB1 = [
    (3.0, "-1.0591", "8.7744e-6", "1.1699e-5", "-1.0003"),
    (2.0, "-1.1738", "4.2160e-4", "5.6214e-4", "-1.0059"),
    (1.5, "-1.3079", "2.6423e-3", "3.5231e-3", "-1.0250"),
    (1.0, "-1.5675", "1.4649e-2", "1.9532e-2", "-1.0998"),
    (0.5, "-2.1515", "7.3718e-2", "9.8291e-2", "-1.3877"),
    (0.3, "-2.6475", "1.4552e-1", "1.9403e-1", "-1.6996"),
    (0.1, "-3.7863", "3.4187e-1", "4.5582e-1", "-2.5056"),
    (0.08, "-4.0223", "3.8494e-1", "5.1326e-1", "-2.6793"),
]
#: Brenner 1961 Table 1 (fs 4.2): alpha, lambda (his alpha = 2 entry is off by 1.1e-5)
BRENNER = [(0.5, "9.2517663"), (1.0, "3.0360641"), (1.5, "1.8374749"), (2.0, "1.4128629"),
           (2.5, "1.2219882"), (3.0, "1.1252465")]
#: fs 4.8 derived GCB II table: alpha, F*_s, T*_s
GCB2 = [(3.0, "1.058738", "0.999826"), (2.0, "1.167112", "0.997100"), (1.5, "1.277957", "0.990123"),
        (1.0, "1.439149", "0.974226"), (0.5, "1.615913", "0.953726"), (0.3, "1.668104", "0.947688"),
        (0.1, "1.696882", "0.944409"), (0.01, "1.700581", "0.943991")]
#: fs 5.1 table: alpha, Shat_t, Shat_r (printed with h/a = cosh(alpha) rounded: 10.0677, 3.7622,
#: 1.5431, 1.1276, 1.005004, 1.00125; the values belong to the exact alpha)
SHAT = [(3.0, "0.004864", "0.000152"), (2.0, "0.037382", "0.002826"),
        (1.0, "0.282341", "0.040184"), (0.5, "0.832169", "0.133839"),
        (0.1, "2.80793", "0.437028"), (0.05, "3.76100", "0.575064")]


def half_ulp(v: str) -> float:
    mant = v.lower().split("e")[0]
    dec = len(mant.split(".")[1]) if "." in mant else 0
    ex = int(v.lower().split("e")[1]) if "e" in v.lower() else 0
    return 0.5 * 10.0 ** (ex - dec)
