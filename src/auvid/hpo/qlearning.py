"""The paper's improved Q-learning hyperparameter search (Sec. 3.3, Eq. 26-27), as a pure state
machine: no torch, no MLflow. It moves through a grid of configurations and is driven by ask and
tell, as Optuna's optimizers are: `ask()` gives the next configuration to evaluate (making, on
the way, the moves to configurations it has evaluated before, which cost nothing: `revisits`),
`tell(state, mse)` its validation MSE. Everything it knows (Q table, random generator,
evaluations, position, the move it waits on) is one JSON-able dict, so a search can stop after
any step and resume exactly.

- State: a configuration, as its flat index into the grid.
- Actions: `any` (the paper's literal reading: the action space is the state space, an action
  moves to that configuration) or `neighbour` (stay, or move one hyperparameter one grid step).
- Reward: -MSE of the configuration moved to, divided by the first configuration's MSE (Eq. 26).
- Q update (Eq. 27): Q(s,a) += alpha (r + gamma max_a' Q(s',a') - Q(s,a)); Q starts at zero.
- Epsilon-greedy with random tie-breaking; epsilon falls linearly with the share of the training
  budget used.
- The improvement: the first episode starts at a random configuration, every later one at the
  best found so far (`start: best`; `start: random` is plain Q-learning). An episode that found
  nothing new makes the next one start at a random configuration not yet evaluated.
"""

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # the settings' source; the agent itself reads no params
    from auvid.params import Search

STAY = 0


@dataclass(frozen=True)
class AgentSettings:
    actions: str  # any | neighbour
    start: str  # best | random
    alpha: float
    gamma: float
    epsilon_start: float
    epsilon_end: float
    epsilon_decay: float  # share of max_trainings over which epsilon falls to epsilon_end
    steps_per_episode: int
    max_trainings: int  # budget: distinct configurations evaluated
    max_episodes: int  # also caps the steps of an agent that only revisits
    replay: int  # stored transitions replayed after every step


def agent_settings(search: "Search") -> AgentSettings:
    """The agent's settings from a params `search` section (params.yaml's), by keyword."""
    return AgentSettings(
        actions=search.actions,
        start=search.start,
        alpha=search.alpha,
        gamma=search.gamma,
        epsilon_start=search.epsilon.start,
        epsilon_end=search.epsilon.end,
        epsilon_decay=search.epsilon.decay,
        steps_per_episode=search.steps_per_episode,
        max_trainings=search.max_trainings,
        max_episodes=search.max_episodes,
        replay=search.replay,
    )


class Grid:
    """The search space: hyperparameter name -> candidate values (sorted, so that a neighbour
    move is one step up or down)."""

    def __init__(self, space: dict[str, list[int]]):
        self.names = tuple(space)
        self.values = tuple(tuple(sorted(v)) for v in space.values())
        self.shape = tuple(len(v) for v in self.values)
        self.size = int(np.prod(self.shape))

    def config(self, state: int) -> dict[str, int]:
        index = np.unravel_index(state, self.shape)
        return {n: v[i] for n, v, i in zip(self.names, self.values, index, strict=True)}

    def state(self, config: dict[str, int]) -> int:
        index = [v.index(config[n]) for n, v in zip(self.names, self.values, strict=True)]
        return int(np.ravel_multi_index(index, self.shape))

    def neighbours(self, state: int) -> list[int]:
        """The configurations one grid step away in one hyperparameter, down then up, in the
        order of the hyperparameters."""
        index = np.unravel_index(state, self.shape)
        out = []
        for dim, (k, n) in enumerate(zip(index, self.shape, strict=True)):
            for moved in (k - 1, k + 1):
                if 0 <= moved < n:
                    at = list(index)
                    at[dim] = moved
                    out.append(int(np.ravel_multi_index(at, self.shape)))
        return out

    def label(self, state: int) -> str:
        return config_label(self.config(state))


def config_label(config: dict) -> str:
    """A configuration as the tables show it: its values in order, "(50, 50, 8, 10)"."""
    return "(" + ", ".join(str(v) for v in config.values()) + ")"


@dataclass(frozen=True)
class Step:
    """One row of the search: a move (or the first episode's start, action None)."""

    episode: int
    step: int  # within the episode; 0 is the start
    state: int | None  # where the agent was
    action: int | None
    next_state: int  # the configuration evaluated or revisited
    mse: float
    reward: float
    epsilon: float
    new: bool  # first evaluation of next_state in this search
    best_state: int
    best_mse: float


class QSearch:
    def __init__(self, grid: Grid, settings: AgentSettings, seed: int):
        if settings.actions not in ("any", "neighbour") or settings.start not in ("best", "random"):
            raise ValueError(f"unknown actions/start in {settings}")
        self.grid, self.settings = grid, settings
        self.rng = np.random.default_rng(seed)
        self.q: dict[tuple[int, int], float] = {}
        self.mse: dict[int, float] = {}  # every configuration evaluated, in order
        self.transitions: list[tuple[int, int, float, int]] = []
        self.episode, self.step, self.steps = 0, 0, 0
        self.state: int | None = None
        self.found_new = False  # in the current episode
        self.scale = 1.0  # the first configuration's MSE
        self.pending: tuple | None = None  # the planned move: (state, action, next, epsilon)
        self.revisits: list[Step] = []  # moves ask() made without an evaluation

    # -- the budget --------------------------------------------------------------------------
    @property
    def evaluations(self) -> int:
        return len(self.mse)

    def epsilon(self) -> float:
        s = self.settings
        budget = min(s.max_trainings, self.grid.size)
        used = min(1.0, self.evaluations / (budget * s.epsilon_decay))
        return s.epsilon_start + (s.epsilon_end - s.epsilon_start) * used

    def done(self) -> bool:
        s = self.settings
        episodes_over = self.episode >= s.max_episodes and self.step >= s.steps_per_episode
        return self.evaluations >= min(s.max_trainings, self.grid.size) or episodes_over

    @property
    def best(self) -> int:
        return min(self.mse, key=lambda state: (self.mse[state], state))

    # -- actions -----------------------------------------------------------------------------
    def actions(self, state: int) -> np.ndarray:
        """Valid actions in `state`: every configuration (`any`), or stay and the on-grid moves
        (`neighbour`: action 2i+1 lowers hyperparameter i by one grid step, 2i+2 raises it)."""
        if self.settings.actions == "any":
            return np.arange(self.grid.size)
        index = np.unravel_index(state, self.grid.shape)
        valid = [STAY]
        for i, (k, n) in enumerate(zip(index, self.grid.shape, strict=True)):
            valid += ([2 * i + 1] if k > 0 else []) + ([2 * i + 2] if k < n - 1 else [])
        return np.array(valid)

    def move(self, state: int, action: int) -> int:
        if self.settings.actions == "any":
            return action
        if action == STAY:
            return state
        index = list(np.unravel_index(state, self.grid.shape))
        dim, up = divmod(action - 1, 2)
        index[dim] += 1 if up else -1
        return int(np.ravel_multi_index(index, self.grid.shape))

    def describe(self, action: int | None) -> str:
        """`start`, `stay`, `n_n1+1`, `batch_size-1`, or (for `any`) the target label."""
        if action is None:
            return "start"
        if self.settings.actions == "any":
            return self.grid.label(action)
        if action == STAY:
            return "stay"
        dim, up = divmod(action - 1, 2)
        return f"{self.grid.names[dim]}{'+1' if up else '-1'}"

    def q_value(self, state: int, actions: np.ndarray) -> np.ndarray:
        return np.array([self.q.get((state, int(a)), 0.0) for a in actions])

    def choose(self, state: int, epsilon: float) -> int:
        """Epsilon-greedy; ties among the greedy actions are broken at random."""
        actions = self.actions(state)
        if self.rng.random() < epsilon:
            return int(self.rng.choice(actions))
        values = self.q_value(state, actions)
        return int(self.rng.choice(actions[values == values.max()]))

    def update(self, state: int, action: int, reward: float, next_state: int) -> None:
        """Eq. 27."""
        future = self.q_value(next_state, self.actions(next_state)).max()
        old = self.q.get((state, action), 0.0)
        self.q[(state, action)] = old + self.settings.alpha * (
            reward + self.settings.gamma * future - old
        )

    # -- one step ----------------------------------------------------------------------------
    def start_episode(self) -> None:
        self.episode, self.step = self.episode + 1, 0
        if self.episode == 1 or self.settings.start == "random":
            self.state = int(self.rng.integers(self.grid.size))
        elif not self.found_new and self.evaluations < self.grid.size:  # stuck: start elsewhere
            unvisited = [s for s in range(self.grid.size) if s not in self.mse]
            self.state = int(self.rng.choice(unvisited))
        else:
            self.state = self.best
        self.found_new = False

    def ask(self) -> int | None:
        """The next configuration (state) to evaluate, or None when the search is done. Moves to
        configurations evaluated before are completed on the way and queued in `revisits`."""
        while self.pending is None or self.pending[2] in self.mse:
            if self.pending is not None:
                self.revisits.append(self._complete(self.mse[self.pending[2]], new=False))
            if self.done():
                return None
            self._plan()
        return self.pending[2]

    def tell(self, state: int, mse: float) -> Step:
        """The validation MSE of the configuration `ask()` returned; the move it completes."""
        if self.pending is None or self.pending[2] != state:
            raise ValueError(f"tell({state}): not the configuration ask() returned")
        return self._complete(float(mse), new=True)

    def pop_revisits(self) -> list[Step]:
        steps, self.revisits = self.revisits, []
        return steps

    def _plan(self) -> None:
        """Choose the next move, starting an episode when the last one is over."""
        if self.state is None or self.step >= self.settings.steps_per_episode:
            self.start_episode()
            if self.episode == 1:  # the first configuration: no move, it sets the reward scale
                self.pending = (None, None, self.state, math.nan)
                return
        epsilon = self.epsilon()
        action = self.choose(self.state, epsilon)
        self.step, self.steps = self.step + 1, self.steps + 1
        self.pending = (self.state, action, self.move(self.state, action), epsilon)

    def _complete(self, mse: float, new: bool) -> Step:
        (state, action, next_state, epsilon), self.pending = self.pending, None
        if new:
            self.mse[next_state] = mse
            self.found_new = True
        if action is None:
            self.scale = mse or 1.0  # (a zero MSE would divide by zero)
            return self._record(None, None, next_state, epsilon, True)
        reward = -self.mse[next_state] / self.scale
        self.update(state, action, reward, next_state)
        self.transitions.append((state, action, reward, next_state))
        for _ in range(self.settings.replay):  # rewards are cached, so replay costs no training
            self.update(*self.transitions[int(self.rng.integers(len(self.transitions)))])
        self.state = next_state
        return self._record(state, action, next_state, epsilon, new)

    def _record(self, state, action, next_state, epsilon, new) -> Step:
        mse = self.mse[next_state]
        best = self.best
        return Step(
            self.episode,
            self.step,
            state,
            action,
            next_state,
            mse,
            -mse / self.scale,
            epsilon,
            new,
            best,
            self.mse[best],
        )

    # -- checkpoints -------------------------------------------------------------------------
    def state_dict(self) -> dict:
        return {
            "rng": self.rng.bit_generator.state,
            "q": [[s, a, v] for (s, a), v in self.q.items()],
            "mse": [[s, v] for s, v in self.mse.items()],
            "transitions": self.transitions,
            "position": [self.episode, self.step, self.steps, self.state, self.found_new],
            "scale": self.scale,
            "pending": None if self.pending is None else list(self.pending),
        }

    def load_state_dict(self, data: dict) -> None:
        self.rng.bit_generator.state = data["rng"]
        self.q = {(s, a): v for s, a, v in data["q"]}
        self.mse = {s: v for s, v in data["mse"]}
        self.transitions = [tuple(t) for t in data["transitions"]]
        self.episode, self.step, self.steps, self.state, self.found_new = data["position"]
        self.scale = data["scale"]
        self.pending = None if data["pending"] is None else tuple(data["pending"])


def run(
    agent: QSearch,
    evaluate: Callable[[int], float],
    on_step: Callable[[Step], None] | None = None,
) -> list[Step]:
    """Drive an agent by ask and tell to its end; every step, revisits included, in order, each
    also handed to `on_step` as soon as it is made (revisits before the next evaluation)."""
    steps = []

    def made(step: Step) -> None:
        steps.append(step)
        if on_step is not None:
            on_step(step)

    while True:
        state = agent.ask()
        for step in agent.pop_revisits():
            made(step)
        if state is None:
            return steps
        made(agent.tell(state, evaluate(state)))
