"""smacfit from Python: SMAC-style reconstruction of highway collisions.

The functions call the library code of the ``smacfit`` command in process (no subprocess) and
return the same objects as its ``--json`` results, as dicts; time histories (``history``) are
numpy arrays. See tools/python/python.md.

    import smacfit
    case = smacfit.load_case("cases/ricsac-01.yaml")
    result = smacfit.fit(case, threads=2)
    for row in smacfit.residual_table(result):
        print(row["evidence"], row["component"], row["normalized"])
"""

import errno
import glob
import importlib.machinery
import json
import math
import numbers
import os
import sys

import numpy


def _missing_module_message():
    """Why ``_smacfit`` is not there, and how to build it; None when a module for this
    interpreter is there (its import failed for another reason, e.g. a missing shared library,
    and that error is the one to show)."""
    package = os.path.dirname(os.path.abspath(__file__))
    suffixes = importlib.machinery.EXTENSION_SUFFIXES
    built = sorted(os.path.basename(f) for f in glob.glob(os.path.join(package, "_smacfit.*")))
    if any(name == "_smacfit" + suffix for name in built for suffix in suffixes):
        return None
    if built:
        return (
            f"smacfit: the compiled module in {package} ({', '.join(built)}) was built for "
            f"another Python than this one ({sys.executable}, Python "
            f"{sys.version_info[0]}.{sys.version_info[1]}): run it with the interpreter it was "
            f"built for, or rebuild it for this one: `cmake -S . -B build "
            f"-DPython_EXECUTABLE={sys.executable}` and `cmake --build build --target "
            f"smacfit_python`"
        )
    return (
        f"smacfit: module not built: the compiled module smacfit._smacfit is missing from "
        f"{package}; run `bash tools/scripts/build.sh smacfit_python` or `cmake --build build "
        f"--target smacfit_python` and import it from build/python (PYTHONPATH=build/python)"
    )


try:
    from . import _smacfit
except ImportError:
    _message = _missing_module_message()
    if _message is None:
        raise
    raise ImportError(_message, name="smacfit._smacfit") from None
from .errors import CaseError, NumericalError  # noqa: E402

__all__ = [
    "Case",
    "CaseError",
    "NumericalError",
    "check",
    "crash",
    "fit",
    "fit_with_report",
    "load_case",
    "report",
    "residual_table",
    "simulate",
    "version",
]

Case = _smacfit.Case
version = _smacfit.version


def _whole(name, value, minimum, maximum=None):
    """``value`` as an int within [minimum, maximum]; ValueError naming the argument otherwise
    (TypeError when it is no whole number at all)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name}: must be a whole number, got {value!r}")
    value = int(value)
    if value < minimum or (maximum is not None and value > maximum):
        bound = f"between {minimum} and {maximum}" if maximum is not None else f">= {minimum}"
        raise ValueError(f"{name}: must be {bound}, got {value}")
    return value


def _posterior_samples(name, samples, minimum):
    """A posterior's samples: a whole number, or "auto" (until converged), which comes back
    as the string itself."""
    if samples == "auto":
        return samples
    return _whole(name, samples, minimum, _smacfit.max_posterior_samples)


def _posterior_call(samples):
    """(samples, until_converged) as the module takes them."""
    return (0, True) if samples == "auto" else (samples, False)


def _fit_arguments(threads, monte_carlo, seed, optimizer, posterior, walkers=None):
    """The arguments of a fit, checked one by one: ValueError (or TypeError) naming the one
    that is wrong, before anything runs."""
    threads = _whole("threads", threads, 1, _smacfit.max_threads)
    monte_carlo = _whole("monte_carlo", monte_carlo, 0, _smacfit.max_monte_carlo_samples)
    posterior = _posterior_samples("posterior", posterior, 0)
    if seed is not None:
        seed = _whole("seed", seed, 0, 2**64 - 1)
    if optimizer is None:
        optimizer = ""
    elif not isinstance(optimizer, str):
        raise TypeError(f"optimizer: must be a name (str), got {optimizer!r}")
    elif optimizer not in _smacfit.optimizers:
        raise ValueError(
            f"optimizer: unknown optimizer {optimizer!r}; expected one of "
            + ", ".join(_smacfit.optimizers)
        )
    if walkers is None:
        walkers = 0
    else:
        walkers = _whole("walkers", walkers, 2)
        if walkers % 2:
            raise ValueError(f"walkers: must be even, got {walkers}")
    return threads, monte_carlo, seed, optimizer, posterior, walkers


def _check_walkers(case, walkers):
    """ValueError naming ``walkers`` when the case's unknowns need more of them."""
    unknowns = len(case.unknowns)
    if walkers and walkers < 2 * unknowns:
        raise ValueError(
            f"walkers: must be at least twice the unknowns of {case.path} "
            f"({unknowns} unknowns: {2 * unknowns}), got {walkers}"
        )


def load_case(path_or_dict, label=None):
    """Reads a case: a path to a YAML or JSON case file, a dict of the same structure (named
    ``label`` in its error messages, ``<dict>`` by default), or a Case (returned as it is).
    Every field is checked; problems raise CaseError with all of them. A path that names no
    file raises FileNotFoundError."""
    if isinstance(path_or_dict, Case):
        return path_or_dict
    if isinstance(path_or_dict, dict):
        if label is not None and not isinstance(label, str):
            raise TypeError(f"label: must be a str, got {label!r}")
        text = json.dumps(path_or_dict, indent=1, allow_nan=False)
        return _smacfit.read_case_text(text, label or "<dict>")
    if isinstance(path_or_dict, (str, os.PathLike)):
        path = os.fspath(path_or_dict)
        if isinstance(path, bytes):
            path = os.fsdecode(path)
        if not os.path.exists(path):
            raise FileNotFoundError(errno.ENOENT, "smacfit: no such case file", path)
        return _smacfit.read_case_file(path)
    raise TypeError(
        f"path_or_dict: give a path, a dict or a smacfit.Case, got a {type(path_or_dict).__name__}"
    )


def check(case):
    """What ``smacfit check`` finds: raises CaseError when the case would not simulate (or
    fit, when it has a fit section); otherwise a dict with the description of what was read
    (``summary``, as printed), what would stop ``crash`` and ``fit`` (``would_not_run``) and
    what reads but may not be what was meant (``warnings``: a number without its unit among
    values in one, ...), as ``check --json``'s ``warnings``: a list of dicts ``{file, line,
    column, field, message}``."""
    return _smacfit.check(load_case(case))


def _arrays(history):
    """The history's series as numpy arrays (the rest as it is)."""
    if isinstance(history, dict):
        return {key: _arrays(value) for key, value in history.items()}
    if isinstance(history, list):
        if history and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in history):
            return numpy.asarray(history)
        if not history:
            return numpy.asarray(history, dtype=float)
        return [_arrays(value) for value in history]
    return history


def _with_arrays(result):
    if "history" in result:
        result["history"] = _arrays(result["history"])
    return result


def simulate(case, history=False):
    """``smacfit simulate --json``: the result object, with the report data (``scene``,
    ``outlines``) and, with ``history=True``, the sampled time history as numpy arrays. The
    GIL is released while the engine runs."""
    if not isinstance(history, bool):
        raise TypeError(f"history: must be True or False, got {history!r}")
    return _with_arrays(_smacfit.simulate(load_case(case), history))


def crash(case, restitution=0.0):
    """``smacfit crash --json``: the CRASH3 estimate, with the coefficient of restitution
    ``restitution`` (0 to 1)."""
    if isinstance(restitution, bool) or not isinstance(restitution, numbers.Real):
        raise TypeError(f"restitution: must be a number, got {restitution!r}")
    if not (math.isfinite(restitution) and 0.0 <= restitution <= 1.0):
        raise ValueError(f"restitution: must be between 0 and 1, got {restitution!r}")
    return _smacfit.crash(load_case(case), float(restitution))


def _fit_output(out):
    """The result of the module's fit, with its arrays (and the posterior's draws)."""
    result = _with_arrays(out["result"])
    if "posterior_samples" in out and "posterior" in result:
        result["posterior"]["draws"] = out["posterior_samples"]
    return result, out["report"]


def fit_with_report(case, threads=1, monte_carlo=0, seed=None, optimizer=None, posterior=0,
                    walkers=None):
    """``fit`` and the Markdown report ``smacfit fit`` prints: ``(result, report)``."""
    arguments = _fit_arguments(threads, monte_carlo, seed, optimizer, posterior, walkers)
    threads, monte_carlo, seed, optimizer, posterior, walkers = arguments
    loaded = load_case(case)
    _check_walkers(loaded, walkers)
    samples, until_converged = _posterior_call(posterior)
    return _fit_output(
        _smacfit.fit(loaded, threads, monte_carlo, seed, optimizer, samples, walkers,
                     until_converged)
    )


def fit(case, threads=1, monte_carlo=0, seed=None, optimizer=None, posterior=0, walkers=None):
    """``smacfit fit --json``: the best fit, its uncertainty, the residuals, CRASH3 beside it
    and the alternatives; with ``monte_carlo=N`` the 5/50/95 % percentiles of N re-fits; with
    ``posterior=N`` the posterior of every unknown from N kept MCMC samples, or with
    ``posterior="auto"`` from as many as it takes to converge (``result["posterior"]``, as
    ``--posterior N`` writes it, and its ``draws``: a numpy array
    of the samples x unknowns, in the units of ``result["unknowns"]``), on ``walkers`` walkers
    (default: the case's ``fit.posterior.walkers``, else 4 per unknown). ``seed`` replaces the
    case's ``fit.random_seed``, ``optimizer`` its ``fit.optimizer``. A fit that did not converge
    is returned (its ``status`` says so; a posterior that did not, its ``converged``); one with
    no usable result raises NumericalError. A bad argument raises ValueError (or TypeError)
    naming it. The GIL is released while it runs, and Ctrl-C stops it within a fraction of a
    second (KeyboardInterrupt, no result)."""
    return fit_with_report(case, threads, monte_carlo, seed, optimizer, posterior, walkers)[0]


def report(result, html=None, svg=None):
    """Writes the HTML report and/or the scene diagram of a ``simulate`` (with its history)
    or ``fit`` result, all-or-nothing; returns the paths written."""
    if not isinstance(result, dict):
        raise TypeError(f"result: must be a result dict, got a {type(result).__name__}")
    return _smacfit.report(result, os.fspath(html) if html else "", os.fspath(svg) if svg else "")


def residual_table(result):
    """The residual table of a fit result as a list of flat dicts, one per component of every
    evidence item and prior (``pandas.DataFrame(residual_table(result))`` gives the table):
    evidence, component, measured, simulated, sigma, normalized, share_of_cost (fraction)."""
    total = result.get("cost") or 0.0
    rows = []
    for block in result.get("residuals", []):
        for i, component in enumerate(block["components"]):
            normalized = block["normalized"][i]
            rows.append(
                {
                    "evidence": block["evidence"],
                    "component": component,
                    "measured": block["measured"][i],
                    "simulated": block["simulated"][i],
                    "sigma": block["sigma"][i],
                    "normalized": normalized,
                    "share_of_cost": normalized * normalized / total if total > 0 else 0.0,
                }
            )
    return rows
