"""SOS's phase machine (strategies/sos/phases.py): the handler table, the bound, what is written."""

from __future__ import annotations

import json

import numpy as np

from bullet_search.maps.cells import UNKNOWN
from bullet_search.maps.occupancy import OccupancyMap
from bullet_search.strategies.base import FollowPath, Idle, RobotView
from bullet_search.strategies.sos import SOSAgent, SOSStrategy
from bullet_search.strategies.sos.phases import PHASE_CALLS_PER_ACT, Phase
from tests.strategies.helpers import make_context

CELL = 0.05
SHAPE = (200, 300)  # 10 m x 15 m


def _agent_and_view(step: int = 0) -> tuple[SOSStrategy, SOSAgent, RobotView]:
    ctx = make_context(SHAPE, 2, 300, 13256, CELL, SOSStrategy)
    strategy = SOSStrategy(ctx, np.random.default_rng(0))
    agent = strategy.make_agent(0)
    assert isinstance(agent, SOSAgent)
    occ = OccupancyMap(SHAPE, CELL)
    occ.replace(np.full(SHAPE, UNKNOWN, dtype=np.uint8))
    return strategy, agent, RobotView(0, step, np.array([2.0, 5.0, 0.0]), occ)


def test_every_phase_but_start_has_its_handler_and_the_written_names_are_the_old_strings():
    assert set(SOSAgent.HANDLERS) == set(Phase) - {Phase.START}
    # what snapshots, result.json's robots[].phase and phase_steps have always written
    assert [p.value for p in Phase] == [
        "start", "begin", "cover", "remnants", "margin", "roam", "done"
    ]  # fmt: skip


def test_the_first_act_chains_start_begin_cover_and_writes_plain_strings(monkeypatch):
    strategy, agent, view = _agent_and_view()
    calls: list[Phase] = []
    for phase, handler in list(SOSAgent.HANDLERS.items()):

        def counted(self, v, phase=phase, handler=handler):
            calls.append(phase)
            return handler(self, v)

        monkeypatch.setitem(SOSAgent.HANDLERS, phase, counted)
    action = agent.act(view)
    assert isinstance(action, FollowPath)
    assert calls == [Phase.BEGIN, Phase.COVER] and agent.phase is Phase.COVER
    snap = agent.snapshot()["phase"]
    assert type(snap) is str and snap == "cover"
    out = strategy.outputs({0: agent})
    assert type(out["robots"][0]["phase"]) is str
    assert all(type(k) is str for k in out["phase_steps"])
    assert json.loads(json.dumps(out))["robots"][0]["phase"] == "cover"


def test_a_chain_longer_than_the_bound_idles_this_step_and_goes_on_at_the_next(monkeypatch):
    _, agent, view = _agent_and_view()
    calls: list[Phase] = []

    def bounce(to: Phase):  # change the phase without acting, for ever
        def handler(self, v):
            calls.append(self.phase)
            self.phase = to
            return None

        return handler

    monkeypatch.setitem(SOSAgent.HANDLERS, Phase.BEGIN, bounce(Phase.MARGIN))
    monkeypatch.setitem(SOSAgent.HANDLERS, Phase.MARGIN, bounce(Phase.BEGIN))
    assert isinstance(agent.act(view), Idle)
    assert len(calls) == PHASE_CALLS_PER_ACT == 8
    assert calls[:3] == [Phase.BEGIN, Phase.MARGIN, Phase.BEGIN]
    assert agent.idle_steps == 1 and agent.phase_steps == {"idle": 1}
    assert agent.phase is Phase.BEGIN  # where the chain got to: the next step starts there
    monkeypatch.setitem(SOSAgent.HANDLERS, Phase.BEGIN, SOSAgent._begin)
    monkeypatch.setitem(SOSAgent.HANDLERS, Phase.MARGIN, SOSAgent._margin)
    assert isinstance(agent.act(RobotView(0, 1, view.pose, view.map)), FollowPath)
    assert agent.phase is Phase.COVER and len(calls) == PHASE_CALLS_PER_ACT
