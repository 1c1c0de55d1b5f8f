"""Compiled kernels of the wave synthesis: FFT bin sums, the wave-integral table lookup, the
BEM coefficients' interpolation and the heave-pitch solve of every wave component.

Each does, element by element and in the same order, the float64 arithmetic of the numpy
expressions it replaces (``np.bincount`` sums, bilinear interpolation, ``np.interp``, complex
products and quotients), compiled without fastmath, so its results are those bits
(tests/test_waves.py, tests/test_heavepitch.py); they exist because numpy's passes over large
complex arrays (one ``bincount`` per series and part, fancy indexing of a 2001 x 101 x 6 complex
table, a dozen temporaries per component in the heave-pitch solve) cost more than the FFT of a
chunk of seas. numpy multiplies complex arrays with a fused multiply-add where the CPU has one
(its SIMD loops): :func:`numpy_complex_product_is_fused` finds out which, once, and
:func:`heave_pitch_response` forms its products the same way.
"""

from __future__ import annotations

import functools

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

_JIT = dict(cache=True, nogil=True)


@intrinsic
def _fma(typingctx, x, y, z):
    """``x * y + z`` rounded once (LLVM's ``llvm.fma.f64``)."""
    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(d, [d, d, d]),
                                            "llvm.fma.f64")
        return builder.call(fn, args)

    return types.float64(types.float64, types.float64, types.float64), codegen


@njit(inline="always", **_JIT)
def _cmul(ar, ai, br, bi, fused):
    """The complex product numpy forms: fused ``(fma(ar, br, -ai bi), fma(ar, bi, ai br))`` or
    plain ``(ar br - ai bi, ar bi + ai br)``."""
    if fused:
        return _fma(ar, br, -(ai * bi)), _fma(ar, bi, ai * br)
    return ar * br - ai * bi, ar * bi + ai * br


@njit(inline="always", **_JIT)
def _cdiv(ar, ai, br, bi):
    """numpy's complex quotient (Smith's algorithm, as its ``divide`` loop)."""
    if abs(br) >= abs(bi):
        if br == 0.0 and bi == 0.0:
            return ar / abs(br), ai / abs(bi)
        rat = bi / br
        scl = 1.0 / (br + bi * rat)
        return (ar + ai * rat) * scl, (ai - ar * rat) * scl
    rat = br / bi
    scl = 1.0 / (bi + br * rat)
    return (ar * rat + ai) * scl, (ai * rat - ar) * scl


@njit(**_JIT)
def _products(a, b, fused, out):
    for r in range(a.shape[0]):
        re, im = _cmul(a[r].real, a[r].imag, b[r].real, b[r].imag, fused)
        out[r] = complex(re, im)


@functools.cache
def numpy_complex_product_is_fused() -> bool:
    """Whether numpy's complex multiply on this machine rounds each part once (FMA), as its SIMD
    loops do where the CPU has FMA; checked on 256 random products against both forms."""
    rng = np.random.default_rng(0)
    a = rng.normal(size=256) + 1j * rng.normal(size=256)
    b = rng.normal(size=256) + 1j * rng.normal(size=256)
    want = a * b
    for fused in (True, False):
        got = np.empty_like(want)
        _products(a, b, fused, got)
        if np.array_equal(got, want):
            return fused
    raise RuntimeError("numpy's complex product matches neither the fused nor the plain form")


@njit(**_JIT)
def bin_spectrum(cell: np.ndarray, values: np.ndarray, n_bins: int, scale: float,
                 dc_scale: float, spec: np.ndarray, out: np.ndarray) -> None:
    """One-sided FFT spectrum of summed components.

    ``out[l, j, b] = scale * sum_r values[r, j]`` over the components r with
    ``cell[r] = l * n_bins + b``, summed in the order of r in ``spec`` (complex128, zero on
    entry); the DC bin (b = 0) is ``dc_scale`` times the real part of its sum. ``out`` is
    ``spec`` itself (float64 series) or a complex64 array of its shape (float32 series: the
    sums in float64, rounded once). Bins from n_bins on stay zero in both.
    """
    n_lead, n_extra = spec.shape[0], spec.shape[1]
    for r in range(cell.shape[0]):
        lead = cell[r] // n_bins
        b = cell[r] - lead * n_bins
        for j in range(n_extra):
            spec[lead, j, b] += values[r, j]
    for lead in range(n_lead):
        for j in range(n_extra):
            out[lead, j, 0] = spec[lead, j, 0].real * dc_scale
            for b in range(1, n_bins):
                s = spec[lead, j, b]
                out[lead, j, b] = complex(s.real * scale, s.imag * scale)


@njit(**_JIT)
def bilinear_complex(table: np.ndarray, x: np.ndarray, y: np.ndarray, x_first: float,
                     x_step: float, y_step: float, out: np.ndarray) -> None:
    """Bilinear interpolation of ``table[i, j, :]`` (complex) at ``u = (x - x_first) / x_step``,
    ``v = |y| / y_step`` (node units, clipped to the table), into ``out[n, :]``."""
    u_max = table.shape[0] - 1.000001
    v_max = table.shape[1] - 1.000001
    for r in range(x.shape[0]):
        u = min(max((x[r] - x_first) / x_step, 0.0), u_max)
        v = min(max(abs(y[r]) / y_step, 0.0), v_max)
        i = int(u)
        j = int(v)
        fu = u - i
        fv = v - j
        gu = 1.0 - fu
        gv = 1.0 - fv
        for m in range(table.shape[2]):
            a = table[i, j, m]
            b = table[i, j + 1, m]
            c = table[i + 1, j, m]
            d = table[i + 1, j + 1, m]
            out[r, m] = complex((a.real * gv + b.real * fv) * gu + (c.real * gv + d.real * fv) * fu,
                                (a.imag * gv + b.imag * fv) * gu + (c.imag * gv + d.imag * fv) * fu)


@njit(**_JIT)
def interp_columns(x: np.ndarray, xp: np.ndarray, fp: np.ndarray, out: np.ndarray) -> None:
    """``out[:, m] = np.interp(x, xp, fp[m])`` for x within ``[xp[0], xp[-1]]`` (the caller
    clips), with numpy's arithmetic: ``slope (x - xp[j]) + fp[j]`` on the interval
    ``xp[j] <= x < xp[j + 1]``, ``fp[j]`` at a node."""
    n_xp = xp.shape[0]
    for r in range(x.shape[0]):
        xv = x[r]
        lo = 0
        hi = n_xp  # xp[lo] <= xv < xp[hi] (hi = n_xp: beyond the last node)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if xp[mid] <= xv:
                lo = mid
            else:
                hi = mid
        for m in range(fp.shape[0]):
            if lo == n_xp - 1 or xp[lo] == xv:
                out[r, m] = fp[m, lo]
                continue
            slope = (fp[m, lo + 1] - fp[m, lo]) / (xp[lo + 1] - xp[lo])
            v = slope * (xv - xp[lo]) + fp[m, lo]
            if np.isnan(v):
                v = slope * (xv - xp[lo + 1]) + fp[m, lo + 1]
                if np.isnan(v) and fp[m, lo] == fp[m, lo + 1]:
                    v = fp[m, lo]
            out[r, m] = v


@njit(**_JIT)
def heave_pitch_response(ints: np.ndarray, w: np.ndarray, u: np.ndarray, coef: np.ndarray,
                         mass: float, i55: float, c33: float, c35: float, c55: float,
                         x_arm: float, speed_coupling: bool, fused: bool,
                         out: np.ndarray) -> None:
    """Heave z, pitch theta and (c0, c1, c2, c3) per unit wave of each component, the float64
    operations of :func:`polarguide.roll.heavepitch.transfer`'s numpy expressions in their order.

    ``ints`` complex[n, 6]: (F3, F5, P0, P1, P2, P3); ``w`` |we| [rad s-1], ``u`` speed [m s-1]
    (float64[n]); ``coef`` float64[n, 4]: a33, b33, a55, b55 at w; ``x_arm`` = x_G - x_ref [m];
    ``fused``: :func:`numpy_complex_product_is_fused`. Into ``out`` complex[n, 6].
    """
    for r in range(w.shape[0]):
        wr = w[r]
        a33 = coef[r, 0]
        b33 = coef[r, 1]
        # h33 = -w w (m + a33) + 1j w b33 + c33 (the imaginary unit times real parts is exact)
        h33r = -wr * wr * (mass + a33) + c33
        h33i = wr * b33
        h55r = -wr * wr * (i55 + coef[r, 2]) + c55
        h55i = wr * coef[r, 3]
        f3r = ints[r, 0].real
        f3i = ints[r, 0].imag
        f5r = ints[r, 1].real
        f5i = ints[r, 1].imag
        pr, pi = _cmul(h33r, h33i, h55r, h55i, fused)
        ar, ai = _cmul(f3r, f3i, h55r, h55i, fused)
        if speed_coupling:
            # h35 = c35 - (b33 + 1j w a33) u: complex; h53 = c35 real
            h35r = c35 - b33 * u[r]
            h35i = -((wr * a33) * u[r])
            dr = pr - h35r * c35
            di = pi - h35i * c35
            br, bi = _cmul(h35r, h35i, f5r, f5i, fused)
        else:
            # h35 = c35 - 0.0, a real: its products are real times complex
            h35r = c35 - 0.0
            dr = pr - h35r * c35
            di = pi
            br = h35r * f5r
            bi = h35r * f5i
        zr, zi = _cdiv(ar - br, ai - bi, dr, di)
        cr, ci = _cmul(h33r, h33i, f5r, f5i, fused)
        tr, ti = _cdiv(cr - c35 * f3r, ci - c35 * f3i, dr, di)
        out[r, 0] = complex(zr, zi)
        out[r, 1] = complex(tr, ti)
        out[r, 2] = complex((ints[r, 2].real - zr) + x_arm * tr,
                            (ints[r, 2].imag - zi) + x_arm * ti)
        out[r, 3] = complex(ints[r, 3].real - tr, ints[r, 3].imag - ti)
        out[r, 4] = ints[r, 4]
        out[r, 5] = ints[r, 5]
