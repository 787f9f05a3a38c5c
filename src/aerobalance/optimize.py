"""Design optimisation: scenario fields as decision variables, run metrics as objectives and
constraints, searched by Optuna and evaluated on the sweep executors (docs/optimize.md).

A spec is a TOML file::

    name = "battery"                      # optional (default: the file's stem)
    base = "sliding-battery"              # a preset, or a scenario .toml (relative to this file)
    duration = 19                         # optional: the preset's figure-eight period, s
    trials = 40                           # trials in all (a rerun continues up to this many)
    batch = 4                             # trials evaluated at once (in parallel)
    seed = 0
    sampler = "nsga2"                     # "tpe", "nsga2" or "random"; default: tpe for one
                                          # objective, nsga2 for several

    [[variables]]
    path = "model.bodies.battery.mass"    # a numeric field of Scenario.to_dict()
    low = 0.5
    high = 3.0                            # log = true for a log-uniform search

    [[objectives]]
    metric = "max_abs_roll_deg"           # a summary key, "added_mass" (kg), or a variable's path
    direction = "minimize"                # or "maximize"

    [[constraints]]
    metric = "joint_range.qc[1]"
    max = 0.125                           # and/or min = …

Why Optuna: one library gives single- and multi-objective search (TPE, NSGA-II), constraints
the samplers respect (infeasible trials are ranked after every feasible one), an ask/tell
interface (so the trials of a batch run on this project's executors, local processes or Ray)
and a journal storage that makes a study resumable after a kill. scipy's differential evolution
is single-objective and cannot resume.

A run that fails or does not complete its task counts as infeasible. The chosen design is the
feasible trial with the best objective (one objective) or, of the feasible Pareto set, the one
nearest the utopia point in objectives scaled to the Pareto set's range (several); it is never a
design that breaks a constraint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from . import schema
from .model import check_keys, field_error
from .outputs import FolderLock
from .sweep.executors import Job, default_workers, local, ray_tasks
from .sweep.paths import kind, parse_path, walk
from .sweep.spec import _base_scenario, build_scenario, summary_keys

SAMPLERS = ("tpe", "nsga2", "random")
DIRECTIONS = ("minimize", "maximize")
ADDED_MASS = "added_mass"  # kg: the design's total mass less the base scenario's
JOURNAL = "study.journal"
_SPEC_KEYS = {"name", "description", "base", "duration", "trials", "batch", "seed", "sampler", "variables"}
_SPEC_KEYS |= {"objectives", "constraints"}


@dataclass(frozen=True)
class Variable:
    path: str
    low: float
    high: float
    log: bool = False


@dataclass(frozen=True)
class Objective:
    metric: str
    direction: str = "minimize"


@dataclass(frozen=True)
class Constraint:
    metric: str
    min: float | None = None
    max: float | None = None

    def violation(self, value: float | None) -> float:
        """≤ 0 when met (Optuna's convention); a missing or non-finite value violates by 1."""
        if value is None or not math.isfinite(value):
            return 1.0
        over = [self.min - value] if self.min is not None else []
        over += [value - self.max] if self.max is not None else []
        return max(over)


@dataclass(frozen=True)
class DesignSpec:
    """A validated optimisation spec (the module docstring gives the TOML form)."""

    name: str
    base: object
    base_dict: dict
    variables: tuple[Variable, ...]
    objectives: tuple[Objective, ...]
    constraints: tuple[Constraint, ...] = ()
    trials: int = 40
    batch: int = 4
    seed: int = 0
    sampler: str = "tpe"
    description: str = ""

    @property
    def metrics(self) -> tuple[str, ...]:
        """The summary keys the runs must report (``termination`` always)."""
        named = [o.metric for o in self.objectives] + [c.metric for c in self.constraints]
        paths = {v.path for v in self.variables}
        return tuple(dict.fromkeys([m for m in named if m != ADDED_MASS and m not in paths] + ["termination"]))


@dataclass
class Trial:
    """One evaluated design: its variables, the metrics of its run, objectives and violations."""

    number: int
    values: dict[str, float]
    metrics: dict = field(default_factory=dict)
    objectives: list[float] = field(default_factory=list)
    violations: list[float] = field(default_factory=list)
    error: str = ""

    @property
    def feasible(self) -> bool:
        completed = not self.error and self.metrics.get("termination") == "completed"
        return completed and all(v <= 0 for v in self.violations)


def _number(field_name: str, value, low=-math.inf, integer=False) -> float:
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or not math.isfinite(value) or value < low:
        what = "an integer" if integer else "a finite number"
        raise field_error(field_name, what + (f" >= {low:g}" if low > -math.inf else ""), value)
    return value


def spec_from_dict(d: dict, root: Path = Path("."), name: str = "design") -> DesignSpec:
    """Validate an optimisation table; ``root`` is the folder a relative ``base`` path is read from."""
    check_keys("optimize", d, _SPEC_KEYS)
    if "base" not in d:
        raise field_error("base", "a preset name or a scenario .toml path", None)
    base = _base_scenario(d["base"], d.get("duration"), Path(root))
    base_dict = base.to_dict()
    variables = []
    for i, t in enumerate(d.get("variables") or []):
        f = f"variables[{i}]"
        check_keys(f, t, {"path", "low", "high", "log"})
        path = t.get("path")
        if not isinstance(path, str):
            raise field_error(f"{f}.path", "a dotted path such as 'model.bodies.battery.mass'", path)
        node, key = walk(base_dict, parse_path(path, f"{f}.path"), path, f"{f}.path")
        if kind(node[key]) != "a number":
            raise field_error(f"{f}.path", "a numeric field", path)
        low, high = _number(f"{f}.low", t.get("low")), _number(f"{f}.high", t.get("high"))
        if not low < high:
            raise field_error(f"{f}", "low < high", [low, high])
        log = t.get("log", False)
        if not isinstance(log, bool) or (log and low <= 0):
            raise field_error(f"{f}.log", "true or false (true needs low > 0)", log)
        variables.append(Variable(path, float(low), float(high), log))
    if not variables:
        raise field_error("variables", "at least one [[variables]] table", None)
    paths = {v.path for v in variables}
    known = set(summary_keys(base)) | {ADDED_MASS} | paths

    def metric(f: str, t: dict) -> str:
        m = t.get("metric")
        if m not in known:
            raise field_error(f"{f}.metric", f"a summary key, {ADDED_MASS!r} or a variable's path", m)
        return m

    objectives = []
    for i, t in enumerate(d.get("objectives") or []):
        check_keys(f"objectives[{i}]", t, {"metric", "direction"})
        direction = t.get("direction", "minimize")
        if direction not in DIRECTIONS:
            raise field_error(f"objectives[{i}].direction", "'minimize' or 'maximize'", direction)
        objectives.append(Objective(metric(f"objectives[{i}]", t), direction))
    if not objectives:
        raise field_error("objectives", "at least one [[objectives]] table", None)
    constraints = []
    for i, t in enumerate(d.get("constraints") or []):
        f = f"constraints[{i}]"
        check_keys(f, t, {"metric", "min", "max"})
        bounds = {k: float(_number(f"{f}.{k}", t[k])) for k in ("min", "max") if k in t}
        if not bounds:
            raise field_error(f, "min, max or both", None)
        constraints.append(Constraint(metric(f, t), **bounds))
    trials = int(_number("trials", d.get("trials", 40), 1, integer=True))
    batch = int(_number("batch", d.get("batch", 4), 1, integer=True))
    schema.check_run_count("grid", [trials])
    sampler = d.get("sampler", "tpe" if len(objectives) == 1 else "nsga2")
    if sampler not in SAMPLERS:
        raise field_error("sampler", f"one of {', '.join(SAMPLERS)}", sampler)
    return DesignSpec(
        name=d.get("name", name),
        base=base,
        base_dict=base_dict,
        variables=tuple(variables),
        objectives=tuple(objectives),
        constraints=tuple(constraints),
        trials=trials,
        batch=batch,
        seed=int(_number("seed", d.get("seed", 0), 0, integer=True)),
        sampler=sampler,
        description=d.get("description", ""),
    )


def load_spec(path) -> DesignSpec:
    """Read and validate an optimisation TOML file."""
    path = Path(path)
    if not path.is_file():
        raise field_error("spec", "an existing optimisation .toml file", str(path))
    return spec_from_dict(schema.read_toml(path, "optimisation file"), path.parent, path.stem)


def walk_value(d: dict, path: str):
    """The value at a dotted path of a scenario dict."""
    node, key = walk(d, parse_path(path), path, "path")
    return node[key]


def _value(spec: DesignSpec, trial: Trial, name: str) -> float | None:
    if name in trial.values:
        return trial.values[name]
    if name == ADDED_MASS:
        design = build_scenario(spec.base_dict, trial.values)
        return design.model.total_mass - spec.base.model.total_mass  # type: ignore[attr-defined]
    v = trial.metrics.get(name)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def _score(spec: DesignSpec, trial: Trial) -> None:
    """Fill a trial's objectives and constraint violations from its metrics (a failed run: every
    constraint violated, so a sampler ranks it after the feasible ones)."""
    if trial.error or trial.metrics.get("termination") != "completed":
        trial.violations = [1.0] * max(1, len(spec.constraints))
    else:
        trial.violations = [c.violation(_value(spec, trial, c.metric)) for c in spec.constraints]
    worst = [math.inf if o.direction == "minimize" else -math.inf for o in spec.objectives]
    values = [_value(spec, trial, o.metric) for o in spec.objectives]
    trial.objectives = [w if v is None or not math.isfinite(v) else v for v, w in zip(values, worst)]


def _sampler(spec: DesignSpec):
    """The samplers read each trial's constraints (set by :func:`optimize` with ``set_constraint``)."""
    import optuna

    if spec.sampler == "nsga2":
        return optuna.samplers.NSGAIISampler(population_size=max(4, spec.batch), seed=spec.seed)
    if spec.sampler == "tpe":
        return optuna.samplers.TPESampler(seed=spec.seed, multivariate=True)
    return optuna.samplers.RandomSampler(seed=spec.seed)


def _study(spec: DesignSpec, out: Path):
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = JournalStorage(JournalFileBackend(str(out / JOURNAL)))
    study = optuna.create_study(
        study_name=spec.name,
        storage=storage,
        sampler=_sampler(spec),
        directions=[o.direction for o in spec.objectives],
        load_if_exists=True,
    )
    # trials a killed run left running are asked again, with the same designs
    for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        study.tell(t.number, state=optuna.trial.TrialState.FAIL)
        study.enqueue_trial(t.params)
    return study


@dataclass
class Outcome:
    """What :func:`optimize` found: every trial, the chosen design and the base scenario's figures."""

    spec: DesignSpec
    trials: list[Trial]
    chosen: Trial | None
    pareto: list[Trial]
    base: Trial

    def value(self, trial: Trial, name: str) -> float | None:
        """A trial's value of a variable, ``added_mass`` or a run metric (None where its run failed)."""
        return _value(self.spec, trial, name)


def _evaluate(spec: DesignSpec, batch: list[Trial], executor: str, workers: int, address: str | None) -> None:
    """Run one batch of designs on the sweep executors and score them."""
    chunks = [(0, [(t.number, f"trial-{t.number}", t.values)]) for t in batch]
    job = Job.single(spec.base_dict, spec.metrics)
    by_number = {t.number: t for t in batch}
    executing = local(chunks, job, workers) if executor == "local" else ray_tasks(chunks, job, workers, address)
    with executing as stream:
        for records in stream:
            for rec in records:
                trial = by_number[rec["index"]]
                trial.metrics, trial.error = rec["metrics"], rec["error"]
                _score(spec, trial)


def pareto_front(trials: list[Trial], objectives: tuple[Objective, ...]) -> list[Trial]:
    """The feasible trials no other feasible trial dominates (better or equal in every objective,
    better in one)."""
    sign = [1.0 if o.direction == "minimize" else -1.0 for o in objectives]
    pts = [(t, [s * v for s, v in zip(sign, t.objectives)]) for t in trials if t.feasible]

    def dominates(a, b):
        return all(x <= y for x, y in zip(a, b)) and any(x < y for x, y in zip(a, b))

    return [t for t, p in pts if not any(dominates(q, p) for _, q in pts)]


def choose(front: list[Trial], objectives: tuple[Objective, ...]) -> Trial | None:
    """The front's design nearest the utopia point, each objective scaled to the front's range."""
    if not front:
        return None
    sign = [1.0 if o.direction == "minimize" else -1.0 for o in objectives]
    cols = list(zip(*[[s * v for s, v in zip(sign, t.objectives)] for t in front]))
    lo, span = [min(c) for c in cols], [(max(c) - min(c)) or 1.0 for c in cols]

    def distance(t: Trial) -> float:
        return math.hypot(*[(s * v - a) / w for s, v, a, w in zip(sign, t.objectives, lo, span)])

    return min(front, key=distance)


def optimize(
    spec: DesignSpec,
    out_dir,
    executor: str = "local",
    workers: int | None = None,
    address: str | None = None,
    progress: bool = True,
) -> Outcome:
    """Run the spec's trials not yet in ``out_dir``'s journal, in batches, then choose the design.

    Rerunning into the same folder continues the study (Optuna's journal there) up to
    ``spec.trials``; the result tables are rebuilt from the journal every time.
    """
    import optuna
    from tqdm import tqdm

    if executor not in ("local", "ray"):
        raise field_error("executor", "'local' or 'ray'", executor)
    workers = default_workers() if workers is None else workers
    out = Path(out_dir)
    lock = FolderLock(out, "optimize.lock")
    study = _study(spec, out)
    done = [t for t in study.get_trials(deepcopy=False) if t.state == optuna.trial.TrialState.COMPLETE]
    with tqdm(total=spec.trials, initial=len(done), unit="trial", desc=spec.name, disable=not progress) as bar:
        while len(done) < spec.trials:
            asked = [study.ask() for _ in range(min(spec.batch, spec.trials - len(done)))]
            batch = []
            for ot in asked:
                values = {
                    v.path: ot.suggest_float(f"x{i}", v.low, v.high, log=v.log) for i, v in enumerate(spec.variables)
                }
                batch.append(Trial(ot.number, values))
            _evaluate(spec, batch, executor, min(workers, len(batch)), address)
            for ot, trial in zip(asked, batch):
                for i, violation in enumerate(trial.violations):
                    ot.set_constraint(f"c{i}", violation)
                ot.set_user_attr("violations", trial.violations)
                ot.set_user_attr("metrics", trial.metrics)
                ot.set_user_attr("error", trial.error)
                study.tell(ot, trial.objectives)
            done += asked
            bar.update(len(asked))
    trials = [
        Trial(
            t.number,
            {v.path: t.params[f"x{i}"] for i, v in enumerate(spec.variables)},
            t.user_attrs.get("metrics", {}),
            list(t.values),
            t.user_attrs.get("violations", []),
            t.user_attrs.get("error", ""),
        )
        for t in study.get_trials(deepcopy=False)
        if t.state == optuna.trial.TrialState.COMPLETE
    ]
    base = Trial(-1, {v.path: float(walk_value(spec.base_dict, v.path)) for v in spec.variables})
    _evaluate(spec, [base], "local", 1, None)
    front = pareto_front(trials, spec.objectives)
    outcome = Outcome(spec, trials, choose(front, spec.objectives), front, base)
    lock.release()
    return outcome


def trial_rows(outcome: Outcome) -> list[dict]:
    """One row per trial (and the base scenario first, as trial −1) for the tables."""
    spec = outcome.spec
    chosen = outcome.chosen.number if outcome.chosen else None
    front = {t.number for t in outcome.pareto}
    rows = []
    for t in [outcome.base, *outcome.trials]:
        row: dict = {"trial": "base" if t.number < 0 else t.number}
        row.update(t.values)
        row.update({o.metric: v for o, v in zip(spec.objectives, t.objectives)})
        for c, violation in zip(spec.constraints, t.violations):
            row.setdefault(c.metric, _value(spec, t, c.metric))
            row[f"{c.metric} violation"] = violation
        row["termination"] = t.metrics.get("termination", "")
        row["feasible"] = t.feasible
        row["pareto"] = t.number in front
        row["chosen"] = t.number == chosen
        row["error"] = t.error
        rows.append(row)
    return rows
