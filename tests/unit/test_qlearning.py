"""The Q-learning agent on its own: update, schedule, action models, and searches over synthetic
reward tables with a known optimum."""

import json

import numpy as np
import pytest

from auvid.hpo.qlearning import STAY, AgentSettings, Grid, QSearch, run

GRID = Grid({"n_n1": [50, 100, 150, 200], "n_n2": [50, 100, 150, 200],
             "batch_size": [8, 16, 32, 64], "time_step": [5, 10, 15, 20]})  # fmt: skip


def settings(**changes) -> AgentSettings:
    base = dict(
        actions="neighbour", start="best", alpha=0.5, gamma=0.5, epsilon_start=1.0,
        epsilon_end=0.1, epsilon_decay=0.7, steps_per_episode=3, max_trainings=60,
        max_episodes=10_000, replay=0,
    )  # fmt: skip
    return AgentSettings(**(base | changes))


def synthetic_table(seed: int) -> np.ndarray:
    """A bowl over the 256 configurations with its minimum at a random corner-free point, plus
    noise that keeps the landscape from being perfectly smooth."""
    rng = np.random.default_rng(1000 + seed)
    optimum, weight = rng.integers(4, size=4), rng.uniform(0.2, 1.0, 4)
    index = np.array(np.unravel_index(np.arange(GRID.size), GRID.shape)).T
    return 1 + ((index - optimum) ** 2 * weight).sum(axis=1) + 0.3 * rng.random(GRID.size)


def evaluations_to_optimum(agent: QSearch, table: np.ndarray) -> int:
    """Run the agent to the end of its budget; the number of evaluations at which it first
    evaluated the optimum (budget + 1 when it never did)."""
    run(agent, table.__getitem__)
    order = list(agent.mse)
    optimum = int(np.argmin(table))
    return order.index(optimum) + 1 if optimum in order else agent.settings.max_trainings + 1


def test_grid_round_trip_and_sorting():
    grid = Grid({"a": [3, 1, 2], "b": [10, 20]})
    assert grid.values == ((1, 2, 3), (10, 20)) and grid.size == 6
    for state in range(grid.size):
        assert grid.state(grid.config(state)) == state
    assert grid.label(grid.state({"a": 2, "b": 20})) == "(2, 20)"


def test_q_update_matches_hand_computation():
    agent = QSearch(GRID, settings(alpha=0.5, gamma=0.9), seed=0)
    s, a = 0, 2  # n_n1 + 1
    s2 = agent.move(s, a)
    agent.q.update({(s2, int(b)): -1.0 for b in agent.actions(s2)})
    agent.q[(s2, STAY)] = -0.4  # the best action in s2
    agent.q[(s, a)] = -0.2
    agent.update(s, a, reward=-1.5, next_state=s2)
    assert agent.q[(s, a)] == pytest.approx(-0.2 + 0.5 * (-1.5 + 0.9 * -0.4 - (-0.2)))


def test_epsilon_falls_linearly_with_the_budget_then_stays():
    agent = QSearch(GRID, settings(max_trainings=100, epsilon_decay=0.5), seed=0)
    seen = []
    for n in [0, 25, 50, 80]:
        agent.mse = {s: 1.0 for s in range(n)}
        seen.append(agent.epsilon())
    assert seen == pytest.approx([1.0, 0.55, 0.1, 0.1])


def test_neighbour_actions_stay_on_the_grid():
    agent = QSearch(GRID, settings(), seed=0)
    corner = GRID.state({"n_n1": 50, "n_n2": 50, "batch_size": 8, "time_step": 5})
    assert sorted(agent.actions(corner)) == [STAY, 2, 4, 6, 8]  # every "up" move, and stay
    inner = GRID.state({"n_n1": 100, "n_n2": 150, "batch_size": 16, "time_step": 10})
    assert len(agent.actions(inner)) == 9
    for action in agent.actions(inner):
        moved = GRID.config(agent.move(inner, int(action)))
        changed = [n for n in GRID.names if moved[n] != GRID.config(inner)[n]]
        assert len(changed) == (0 if action == STAY else 1)
    assert agent.describe(3) == "n_n2-1"


def test_any_actions_are_the_state_space():
    agent = QSearch(GRID, settings(actions="any", steps_per_episode=1), seed=0)
    assert len(agent.actions(17)) == GRID.size and agent.move(17, 200) == 200
    steps = run(agent, synthetic_table(0).__getitem__)
    assert len(steps) == agent.steps + 1  # every move, and the first configuration
    # Q at zero and negative rewards: the greedy choice is any configuration not yet tried.
    assert len(agent.mse) == 60 and agent.steps >= 59


@pytest.mark.parametrize("actions", ["neighbour", "any"])
def test_checkpoint_resume_is_exact(actions):
    table = synthetic_table(3)
    whole = QSearch(GRID, settings(actions=actions, max_trainings=40), seed=7)
    evaluations_to_optimum(whole, table)
    first = QSearch(GRID, settings(actions=actions, max_trainings=40), seed=7)
    for _ in range(8):
        state = first.ask()
        first.tell(state, table[state])
    first.ask()  # a move planned, its training cut short: the checkpoint holds it
    resumed = QSearch(GRID, settings(actions=actions, max_trainings=40), seed=99)
    resumed.load_state_dict(json.loads(json.dumps(first.state_dict())))  # as saved
    evaluations_to_optimum(resumed, table)
    assert list(resumed.mse) == list(whole.mse) and resumed.q == whole.q


def test_a_stuck_episode_restarts_at_an_unvisited_configuration():
    agent = QSearch(GRID, settings(), seed=0)
    agent.tell(agent.ask(), 1.0)
    agent.step, agent.found_new = agent.settings.steps_per_episode, False
    agent.start_episode()
    assert agent.state not in agent.mse


def test_neighbour_best_start_finds_the_optimum_and_beats_random_starts():
    """The synthetic study (benchmarks/search_synthetic.py): with 3 steps per episode the
    improved agent found the optimum of 256 configurations within 40 evaluations for 99 of 100
    seeds (random search: 18). Here: at least 40 of 50 seeds, and on average no more
    evaluations with `start: best` than with `start: random`."""
    best = [
        evaluations_to_optimum(QSearch(GRID, settings(), s), synthetic_table(s)) for s in range(50)
    ]
    plain = [
        evaluations_to_optimum(QSearch(GRID, settings(start="random"), s), synthetic_table(s))
        for s in range(50)
    ]
    assert sum(n <= 40 for n in best) >= 40
    assert np.mean(best) <= np.mean(plain)


def test_ask_and_tell():
    agent = QSearch(GRID, settings(), seed=4)
    state = agent.ask()
    assert agent.ask() == state  # asked again before the answer: the same configuration
    with pytest.raises(ValueError, match="not the configuration ask"):
        agent.tell((state + 1) % GRID.size, 1.0)
    first = agent.tell(state, 2.0)
    assert first.new and first.action is None and agent.scale == 2.0
    table = synthetic_table(4)
    steps = [first] + run(agent, table.__getitem__)
    assert sum(step.new for step in steps) == agent.evaluations == 60
    assert [s.next_state for s in steps if s.new] == list(agent.mse)
