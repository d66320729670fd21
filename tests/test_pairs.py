import numpy as np

from sb3_sail.envs.pairs import PairBuffer


def test_mark_take_and_copies():
    buf = PairBuffer()
    buf.enabled = True
    obs = np.zeros((2, 3))
    buf.add(obs, np.array([0, 1]))
    obs[:] = 5  # the buffer keeps what it was given, not a view
    buf.mark()
    buf.add(np.ones((3, 3)), np.array([1, 1, 0]))
    recent_obs, recent_acts = buf.since_mark()
    assert recent_obs.shape == (3, 3) and recent_acts.tolist() == [1, 1, 0]
    all_obs, _ = buf.take()
    assert len(all_obs) == 5 and all_obs[:2].sum() == 0
    assert len(buf) == 0 and len(buf.since_mark()[0]) == 0


def test_nothing_is_kept_until_enabled():
    buf = PairBuffer()
    buf.add(np.zeros((2, 3)), np.zeros(2))
    assert len(buf) == 0


def test_segments_since_marks_and_dropping_old_ones():
    buf = PairBuffer()
    buf.enabled = True
    for rollout in range(3):
        buf.mark()
        buf.add(np.full((2, 1), rollout), np.zeros(2))
    assert buf.since_mark()[0].ravel().tolist() == [2, 2]
    assert buf.since_mark(2)[0].ravel().tolist() == [1, 1, 2, 2]
    assert len(buf.since_mark(5)[0]) == 6  # fewer marks than asked: everything
    buf.keep_last(1)
    assert len(buf) == 2 and buf.since_mark(3)[0].ravel().tolist() == [2, 2]
    buf.mark()
    buf.add(np.full((1, 1), 3), np.zeros(1))
    assert buf.since_mark(2)[0].ravel().tolist() == [2, 2, 3]


def test_first_absorbing_only_keeps_each_environments_first_absorbing_pair():
    buffer = PairBuffer(first_absorbing_only=True)
    buffer.enabled = True
    ordinary, absorbing = [5.0, 0.0], [0.0, 1.0]
    # two environments: env 0 is absorbed at step 1, env 1 at step 2; env 0 starts a new episode at step 3
    steps = [[ordinary, ordinary], [absorbing, ordinary], [absorbing, absorbing], [ordinary, absorbing]]
    for obs in steps:
        buffer.add(np.array(obs), np.zeros(2))
    obs, acts = buffer.take()
    assert len(obs) == 6 and len(acts) == 6  # 8 pairs less env 0's second and env 1's second absorbing pair
    assert (obs[:, 1] > 0.5).sum() == 2


def test_the_last_segments_actions_are_replaced_step_by_step_past_left_out_pairs():
    buffer = PairBuffer(first_absorbing_only=True)
    buffer.enabled = True
    buffer.add(np.array([[5.0, 0.0], [5.0, 0.0]]), np.zeros((2, 1)))
    buffer.mark()
    ordinary, absorbing = [5.0, 0.0], [0.0, 1.0]
    for obs in ([absorbing, ordinary], [absorbing, ordinary]):  # env 0's second absorbing pair is left out
        buffer.add(np.array(obs), np.zeros((2, 1)))
    sampled = np.array([[[1.0], [2.0]], [[3.0], [4.0]]])  # one row per step, one action per environment
    buffer.replace_actions(sampled)
    _, acts = buffer.since_mark()
    assert acts.ravel().tolist() == [1.0, 2.0, 4.0]
    _, everything = buffer.take()
    assert everything.ravel().tolist() == [0.0, 0.0, 1.0, 2.0, 4.0]  # the earlier segment keeps its own
    buffer = PairBuffer()
    buffer.enabled = True
    buffer.mark()
    buffer.add(np.array([ordinary, ordinary]), np.zeros((2, 1)))
    try:
        buffer.replace_actions(sampled)
    except ValueError as error:
        assert "actions of 2 steps for a segment of 1" in str(error)
    else:
        raise AssertionError("a mismatch must be refused")
