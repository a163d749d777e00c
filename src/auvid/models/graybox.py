"""The gray-box family `graybox`: the change of the body velocities (u, v, w, p, q, r) over one
step as a linear combination of the terms of the vehicle's library (`fossen`, a Fossen-type
6-DOF model, docs/graybox.md; `mmg`, a ship's in the horizontal plane, docs/vessels.md),
identified in closed form; position and attitude follow from the rigid-body kinematics, as in the
hybrid. No network: the family is the model. M^-1 mixes every term into every degree of freedom,
so each velocity change regresses on the whole library. The actuators' positions are first-order
lags of the commands, their time constants picked on the validation windows. `integration`:
`euler`, the terms at the step's start; `trapezoidal`, the mean of the terms at its start and end
(solved by fixed-point iteration), which a fast mode such as roll (period 1.2 s, 12 steps) needs.
"""

import copy
import math
from typing import NamedTuple

import numpy as np
import torch

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import FEATURE_NAMES, TARGET_NAMES
from auvid.errors import AuvidError
from auvid.models.base import Family
from auvid.models.fossen import FOSSEN, GROUPS, service_refit
from auvid.models.hybrid import VELOCITIES, body_changes
from auvid.models.library import DOFS, Library, advanced, lagged
from auvid.models.mmg import MMG
from auvid.models.observer import OBSERVED, observe
from auvid.models.ridge import standardised_ridge
from auvid.models.sums import lagged_sums, run_parts

INTEGRATIONS = ("euler", "trapezoidal")
LIBRARIES: dict[str, Library] = {"fossen": FOSSEN, "mmg": MMG}  # a 6-DOF AUV's, a ship's
ITERATIONS = 3  # of the trapezoidal step's fixed point: each shrinks its error about 4-fold


class Design(NamedTuple):
    """What a fit regresses, whatever K: the terms x (n, p) of the training windows' steps (at
    their last rows; trapezoidal: the mean of those and of the next rows, where a window's next
    row is the next window's last), the velocity changes y (n, 6), the windows' times, and the
    terms kept (a term equal to a later one on every sample, u*u and |u|u while the vehicle only
    goes ahead, is left out, so that its coefficient is not split between the two)."""

    family: "GrayboxFamily"  # without coefficients: the settings the design was built with
    x: np.ndarray
    y: np.ndarray
    t: np.ndarray
    kept: list[int]

    @classmethod
    def of(
        cls, train, scaler, dt, time_step, groups, lags_s, integration, hull_m, library="fossen"
    ) -> "Design":
        lags = [lags_s[0], lags_s[1], lags_s[1]]
        family = GrayboxFamily(
            scaler, dt, list(groups), lags, integration=integration, hull_m=hull_m, library=library
        )
        inputs = family.inputs(train["inputs"][:, -time_step:])[:, -1]
        states, actuators = inputs[:, :8], inputs[:, 8:]
        x, y, t = family.terms(states, actuators), family.targets(train), train["t"]
        if integration == "trapezoidal":
            now = np.flatnonzero(np.isclose(np.diff(t), dt))
            x = 0.5 * (x[now] + family.terms(states[now + 1], actuators[now]))
            y, t = y[now], t[now]
        later = range(x.shape[1])
        kept = [i for i in later if not any(np.allclose(x[:, i], x[:, j]) for j in later[i + 1 :])]
        return cls(family, x, y, t, kept)

    def fit(
        self,
        alpha: float,
        sum_steps: int | list[int],
        instruments: int = 0,
        run_offsets: bool = False,
    ) -> "GrayboxFamily":
        """The family fitted on this design (see `GrayboxFamily.fit`)."""
        steps = [sum_steps] * len(DOFS) if isinstance(sum_steps, int) else list(sum_steps)
        base = self.family
        family = copy.copy(base)
        family.sum_steps, family.instruments = steps, instruments
        family.run_offsets = run_offsets
        family.coefficients = np.zeros((self.x.shape[1], len(DOFS)))
        family.standard_errors = np.full_like(family.coefficients, np.nan)
        family.intercept, kept, dt = np.zeros(len(DOFS)), self.kept, base.dt
        modelled = [DOFS.index(d) for d in base.library_terms.dofs]  # the others stay 0
        for k in sorted({steps[d] for d in modelled}):
            dofs = [i for i in modelled if steps[i] == k]
            # lag 0: every run, and least squares
            x, y, w, first = lagged_sums(
                self.x[:, kept], self.y[:, dofs], self.t, dt, k, instruments
            )
            w = w if instruments else None
            parts = run_parts(self.t, dt, first) if run_offsets else None
            coefficients, intercept, errors = standardised_ridge(x, y, alpha, parts, w)
            family.coefficients[np.ix_(kept, dofs)] = coefficients
            family.intercept[dofs] = intercept / k
            # overlapping sums share their residuals: about 1 / K of them are independent
            family.standard_errors[np.ix_(kept, dofs)] = errors * np.sqrt(k)
        return family


class GrayboxFamily(Family):
    name = "graybox"
    n_features = 0  # no network
    n_targets = len(DOFS)

    def __init__(
        self,
        scaler: MinMaxScaler,
        dt: float,
        groups: list[str],
        lags_s: list[float],
        coefficients: np.ndarray | None = None,
        intercept: np.ndarray | None = None,
        standard_errors: np.ndarray | None = None,
        sum_steps: list[int] | None = None,
        integration: str = "euler",
        instruments: int = 0,
        hull_m: list[float] | None = None,
        observer: dict | None = None,
        library: str = "fossen",
        run_offsets: bool = False,
    ):
        """`coefficients` (terms, 6): physical velocity change per step per unit of each term;
        `lags_s`: the time constants of the propeller and of both fins; `sum_steps`: the K each
        degree of freedom was fitted with and `instruments` the lag of its instruments (0: least
        squares), records; `integration`: one of INTEGRATIONS; `hull_m`: the hull's extent
        along the body x axis, aft and fore (m), which the cross-flow integral runs over;
        `observer`: {rows, gains} of the start state's observer (`models.observer`; None: a
        rollout starts from the recorded state); `library`: the term library, one of LIBRARIES;
        `run_offsets`: whether every run of the training windows had its own intercept, a
        record."""
        super().__init__(scaler, dt)
        if integration not in INTEGRATIONS:
            raise AuvidError(f"graybox.integration: {integration!r}; choose one of {INTEGRATIONS}")
        if library not in LIBRARIES:
            raise AuvidError(f"graybox library {library!r}; choose one of {sorted(LIBRARIES)}")
        self.library, self.library_terms = library, LIBRARIES[library]
        self.run_offsets = run_offsets
        self.groups, self.lags_s, self.integration = list(groups), list(lags_s), integration
        self.sum_steps, self.instruments = list(sum_steps or [1] * len(DOFS)), instruments
        self.coefficients, self.intercept = coefficients, intercept
        self.standard_errors = standard_errors
        if "crossflow" in groups and hull_m is None:
            raise AuvidError(
                "the gray-box's crossflow terms need the hull's extent (graybox.hull_m); a "
                "checkpoint from before the cross-flow integral: rebuild it (dvc repro)"
            )
        self.hull_m = None if hull_m is None else list(hull_m)
        self.observer = observer
        self.features = scaler.select(FEATURE_NAMES)
        self.span = scaler.select(TARGET_NAMES).span

    @classmethod
    def fit(
        cls,
        train: dict[str, np.ndarray],
        scaler: MinMaxScaler,
        dt: float,
        time_step: int,
        groups: tuple[str, ...] = tuple(GROUPS),
        lags_s: tuple[float, float] = (1.0, 0.1),
        alpha: float = 1e-6,
        sum_steps: int | list[int] = 1,
        integration: str = "euler",
        instruments: int = 0,
        hull_m: tuple[float, float] | None = None,
        library: str = "fossen",
        run_offsets: bool = False,
    ) -> "GrayboxFamily":
        """Ridge least squares of the velocity changes on the terms (standardised, penalty
        `alpha` per sample), with the coefficients' standard errors; `lags_s`: (propeller, fins).
        `sum_steps` K > 1 (one for all, or one per degree of freedom): the change over K
        consecutive steps on the sum of the terms along them (still linear in the coefficients;
        the signal grows K-fold, the noise of the two end readings does not). `instruments` L >
        0: instrumental variables, the sums of the terms over the run L windows before
        (`lagged_sums`), so that the noise of the readings in the terms does not shrink their
        coefficients (a measured roll of small amplitude damps and slows the fitted roll).
        `library`: the term library (LIBRARIES; its degrees of freedom are fitted, the others'
        changes are 0); `run_offsets`: an unpenalised intercept per run of consecutive windows
        (a trial's own asymmetry, its neutral rudder angle, does not bias the shared
        coefficients; the family keeps their mean)."""
        settings = groups, lags_s, integration, hull_m, library
        design = Design.of(train, scaler, dt, time_step, *settings)
        return design.fit(alpha, sum_steps, instruments, run_offsets)

    @classmethod
    def options(cls, params) -> dict:
        cfg, alpha = params.graybox, params.common.ridge_alpha
        options = {"groups": tuple(cfg.terms), "integration": cfg.integration}
        options |= {"hull_m": tuple(cfg.hull_m), "library": cfg.library}
        return options | {"alpha": alpha, "instruments": cfg.instruments}

    def build(self, config):
        raise AuvidError(
            "the graybox family has no network to train: it is identified in closed form "
            "(stage train_graybox)"
        )

    def rows(self, time_step: int, stored: int) -> int:
        return stored  # the whole window: its actuator lags must forget where they started

    def readings(self, windows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Normalised windows (n, T, 12) -> phi, theta, u..r (n, T, 8) and the commands (n, T,
        3), n in rev/s."""
        physical = self.features.inverse(windows.astype(np.float64))
        return physical[..., [0, 1, 3, 4, 5, 6, 7, 8]], physical[..., 9:12] * [1 / 60, 1.0, 1.0]

    def inputs(self, windows: np.ndarray, observed: bool = False) -> np.ndarray:
        """Normalised windows (n, T, 12) -> phi, theta, u..r at their last row (`observed`: its
        estimate, `models.observer`), the actuator positions over the step after it (n, 1, 11)."""
        states, commands = self.readings(windows)
        last = observe(self, states, commands, **self.observer) if observed else states[:, -1]
        actuators = lagged(commands, self.dt, np.asarray(self.lags_s))
        return np.concatenate([last, actuators], axis=1)[:, None]

    def predictor(self, regress):
        """With an observer: each step from its estimate of the current state, the estimate's
        distance from the reading added to the step's change (the rollout continues from it)."""
        if self.observer is None:
            return super().predictor(regress)

        def predict(windows: np.ndarray, states: np.ndarray) -> np.ndarray:
            inputs, start = self.inputs(windows, observed=True), states.copy()
            start[:, OBSERVED] = inputs[:, -1, :8]
            return self.changes(regress(inputs), start) + (start - states) / self.span

        return predict

    def targets(self, windows: dict[str, np.ndarray]) -> np.ndarray:
        return windows["targets"][:, VELOCITIES].astype(np.float64) * self.span[VELOCITIES]

    def terms(self, states, actuators):
        """The library's terms (n, terms) of this family's groups (`fossen.columns`,
        `mmg.columns`)."""
        options = {"hull_m": self.hull_m} if self.library == "fossen" else {}
        return self.library_terms.terms(self.groups, states, actuators, **options)

    def velocity_change(self, states, commands):
        """Physical velocity changes (n, 6) from phi, theta, u..r (n, 8) and the window's
        commands (n, T, 3), n in rev/s: numpy arrays or torch tensors (the hybrid's residual)."""
        return self.step(states, lagged(commands, self.dt, np.asarray(self.lags_s)))

    def step(self, states, actuators):
        """Physical velocity changes (n, 6) over the step from phi, theta, u..r (n, 8) and the
        actuator positions (n, 3): numpy arrays or torch tensors."""
        coefficients, intercept = self.coefficients, self.intercept
        if isinstance(states, torch.Tensor):
            like = {"dtype": states.dtype, "device": states.device}
            coefficients, intercept = (
                torch.as_tensor(a, **like) for a in (coefficients, intercept)
            )
        start = self.terms(states, actuators)
        change = start @ coefficients + intercept
        if self.integration == "euler":
            return change

        def iterate(change):
            end = self.terms(advanced(states, change, self.dt), actuators)
            return 0.5 * (start + end) @ coefficients + intercept

        with torch.no_grad():  # a gradient through the last iteration only: the hybrid's is
            for _ in range(ITERATIONS - 1):  # within the fixed point's contraction of exact
                change = iterate(change)
        return iterate(change)

    def refit(
        self, model: None, windows: dict[str, np.ndarray], time_step: int, alpha: float
    ) -> "GrayboxFamily":
        """The monitor's re-identification: a copy with, per degree of freedom, disjoint term
        groups (propeller n|n| n u, rudder, stern planes, Coriolis, the rest) scaled by (1 + s),
        the other degrees of freedom's modelled changes added with weights m and the parts of the
        rigid-body Coriolis force with weights c (a payload changes the inverse mass matrix that
        mixes every force, and the rigid body's share of the Coriolis products), and the intercept
        moved, all fitted by the standardised ridge (penalty `alpha`) to the residual's K-step
        sums on `windows`: what 30-160 s pin down, where a refit of every term follows collinear
        terms anywhere (a library without service groups, mmg, refits every term)."""
        lags = (self.lags_s[0], self.lags_s[1])
        settings = self.groups, lags, self.integration, self.hull_m, self.library
        design = Design.of(windows, self.scaler, self.dt, time_step, *settings)
        if self.library != "fossen":  # no service groups: every term refitted, with `alpha`
            family = design.fit(alpha, self.sum_steps, self.instruments, self.run_offsets)
            family.observer = self.observer
            return family
        family = copy.copy(self)
        family.coefficients, family.intercept = service_refit(self, design, alpha)
        return family

    def regress(self, inputs: np.ndarray) -> np.ndarray:
        """The identified model: physical velocity changes (n, 6) from `inputs` (n, 1, 11)."""
        return self.step(inputs[:, -1, :8], inputs[:, -1, 8:])

    def changes(self, outputs: np.ndarray, states: np.ndarray) -> np.ndarray:
        return body_changes(np.asarray(outputs, dtype=np.float64), states, self.dt, self.span)

    @property
    def label(self) -> str:
        lags = f", lags {self.lags_s[0]:g} s (propeller), {self.lags_s[1]:g} s (fins)"
        modelled = self.library_terms.dofs
        sums = ", ".join(f"{d} {self.sum_steps[DOFS.index(d)]}" for d in modelled)
        label = f"{'+'.join(self.groups)}: {len(self.coefficients)} terms, {self.integration}"
        label += (lags if any(self.lags_s) else "") + f", sums of K ({sums})"
        label += ", an intercept per run" if self.run_offsets else ""
        return label + (f", observer gains {self.observer['gains']}" if self.observer else "")

    def coefficient_table(self) -> list[dict]:
        """One row per term and degree of freedom: value and standard error (the velocity change
        per step per unit of the term; a term left out for repeating another: 0, no error), of
        the degrees of freedom the library models."""
        names = self.library_terms.names(self.groups)
        dofs = [(d, DOFS.index(d)) for d in self.library_terms.dofs]
        return [
            {"term": term, "dof": dof, "value": values[i], "standard_error": errors[i]}
            for term, values, errors in zip(
                names, self.coefficients, self.standard_errors, strict=True
            )
            for dof, i in dofs
        ] + [
            {"term": "1", "dof": dof, "value": self.intercept[i], "standard_error": math.nan}
            for dof, i in dofs
        ]

    def to_dict(self) -> dict:
        arrays = ("coefficients", "intercept", "standard_errors")
        return self.settings() | {name: getattr(self, name).tolist() for name in arrays}

    @classmethod
    def from_dict(cls, data: dict, scaler: MinMaxScaler) -> "GrayboxFamily":
        arrays = [np.asarray(data[k]) for k in ("coefficients", "intercept", "standard_errors")]
        # checkpoints from before the choices: the explicit step, least squares
        settings = data["sum_steps"], data.get("integration", "euler"), data.get("instruments", 0)
        settings += (data.get("hull_m"), data.get("observer"), data.get("library", "fossen"))
        settings += (data.get("run_offsets", False),)
        return cls(scaler, data["dt"], data["groups"], data["lags_s"], *arrays, *settings)

    def settings(self) -> dict:
        settings = super().settings() | {
            "groups": self.groups,
            "lags_s": self.lags_s,
            "sum_steps": self.sum_steps,
            "integration": self.integration,
            "instruments": self.instruments,
            "hull_m": self.hull_m,
        }
        if self.library != "fossen":  # only then: the AUV's trial keys still hold
            settings |= {"library": self.library, "run_offsets": self.run_offsets}
        if self.observer:  # only then: the trial keys from before the observer still hold
            settings["observer"] = self.observer
        return settings
