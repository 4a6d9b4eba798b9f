"""A pair whose heavy victim creeps in a grip sets it down and grasps it afresh instead of carrying on
until it slips out (Figure 8 seed 5, dependent trial 6 on dense Jacobians: turning and reversing in a
tight spot, a handle crept from 8 to 50 mm in 12 s and the victim fell). The creep is provoked here by a
threshold below what any carry reaches, not scripted."""

from behaviours.test_behaviours import run, scene_of

from sitrobot.behaviours import BehaviourContext, BehaviourParams, JointCarry


def test_a_pair_sets_a_slipping_prop_down_grasps_it_again_and_delivers_it():
    scene, physics = scene_of(["victim_heavy"], seed=3)
    # 2 mm: every carry's slip passes it soon after the lift (1 mm); one regrasp, then it carries on
    params = BehaviourParams(pair_regrasp_slip_m=0.002, grasp_attempts=2)
    context = BehaviourContext(scene, physics, params)
    carry = JointCarry(context, ("robot", "operator"), "rescue")
    run(physics, [carry], limit_s=180.0)
    reasons = [t["reason"] for t in carry.summary()["transitions"]]
    set_down = [k for k, r in enumerate(reasons) if "setting it down to grasp it again" in r]
    assert len(set_down) == 1  # bounded by the grasp attempts
    k = set_down[0]
    assert reasons[k + 1].endswith("on the floor") and reasons[k + 2] == "both grippers open"
    assert reasons[k + 3].startswith("back to victim_heavy_0 to grasp it again")
    assert carry.success and carry.attempts == 2
    assert any(r.startswith("victim_heavy_0 inside triage") for r in reasons[k:])
