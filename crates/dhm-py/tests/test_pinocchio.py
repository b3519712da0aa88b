"""dhm's algorithms against Pinocchio, an implementation that shares no code with them.

The built-in human goes to Pinocchio as URDF (``Model.to_urdf()`` -> ``pin.buildModelFromXML``), and
both evaluate forward kinematics, frame poses, Jacobians and velocities, RNEA, ABA and CRBA (and
the nonlinear effects, centre of mass and energies) on the same random states: q within the limits,
random v, a, tau, a random base pose, gravity, a random external wrench on every body. A second
model welds four joints of the human (fixed joints in mid-chain), and a free-flyer root in
Pinocchio checks dhm's moving base. The same tests run on third-party URDFs that the pip package
``example-robot-data`` installs (``ROBOTS``), each read by both from the same text, where every
link and joint is a frame of both (dhm's ``link`` / ``joint`` frames, Pinocchio's ``BODY`` /
``JOINT`` / ``FIXED_JOINT`` frames). Agreement is a norm-based relative error,
``|got - want| / max(|want|, FLOOR)`` (Frobenius norms of the whole vector or matrix), below
1e-12 (``TOL``; ``TOL_SOLVED`` for the one reference solved here from Pinocchio's mass matrix); each
test prints its worst case and the worst absolute entry (``pytest -s``).

Conventions, converted here and nowhere else:

- Spatial vectors: dhm ``[angular; linear]``, Pinocchio linear first (``pin.Motion``/``pin.Force``
  take ``(linear, angular)``, Jacobian rows are ``[linear; angular]``): ``swap`` below.
- Joint order: Pinocchio's URDF parser visits the children of a link in its own order, so its q/v
  order is not dhm's; every vector and matrix is permuted by joint name (``Pair.q_index``,
  ``Pair.v_index``).
- Links and joints: ``to_urdf`` writes a massless root link (``base``) for dhm's base, one link
  per dhm body with the body's name, and one joint per body with the joint's name (``fixed`` for
  a fixed joint); dhm's import makes a body of every link but a massless root (the base). Pinocchio
  makes a joint of each movable URDF joint and merges a link on a fixed joint into its parent
  joint, keeping a ``BODY`` frame per link with the link's placement in that joint's frame
  (``Pair.body_frame``). dhm's operational frames are ``<dhm:frame>`` elements, which Pinocchio
  ignores: the test adds them as ``OP_FRAME``s from the same URDF text. A dhm link frame is the
  Pinocchio ``BODY`` frame of its name, a joint frame the ``JOINT`` or ``FIXED_JOINT`` frame.
- Base: dhm's base is the URDF root link; Pinocchio's universe is that link's frame. dhm puts the
  base at ``world_from_base`` (random here); Pinocchio's results are in base coordinates, so its
  poses are premultiplied by ``world_from_base`` and its world-axes Jacobians rotated.
- Gravity: dhm folds it into the base acceleration, ``BaseMotion.fixed(g, X)`` = ``[0; -Rᵀg]``
  (base axes); Pinocchio's ``model.gravity`` (linear first, universe = base axes) is ``Rᵀg``,
  and its RNEA starts from the universe acceleration ``-model.gravity``: the same thing.
- External wrenches: dhm takes one ``[moment; force]`` per body, in body axes about the body
  origin; Pinocchio one ``pin.Force`` per joint, in the joint frame about the joint origin. Each
  body's wrench is moved into its Pinocchio joint's frame with the body's placement there
  (``joint_from_body.act``) and summed per joint; wrenches on bodies welded to the base land on
  the universe, which Pinocchio (like dhm) leaves out of the joint torques.
- Totals: Pinocchio's mass, centre of mass and potential energy leave out the universe's inertia,
  where the links welded to the base went; the test adds it back.
- Moving base: Pinocchio's free-flyer (q, v, a) are the base pose ([p; quaternion xyzw]), its twist
  in base axes and that twist's derivative, linear first; dhm's ``BaseMotion`` has the same twist
  and acceleration angular first, with gravity folded in (``- [0; Rᵀg]``).
"""

import importlib.metadata
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Optional

import numpy as np
import pytest

import dhm

pin = pytest.importorskip("pinocchio", reason="Pinocchio (pip package `pin`) is the reference implementation")

G = np.array([0.0, 0.0, -9.81])
N_STATES = 120
TOL = 1e-12
# For a reference that Pinocchio does not compute but the test solves from Pinocchio's mass matrix
# (ABA on a prescribed moving base): its error grows with M's condition number (up to 2e-11 on the
# two human models, 3e-14 on the robots).
TOL_SOLVED = 1e-10
# Absolute floor of the reference's norm, in its units, for quantities that are (nearly) zero.
FLOOR = 1e-6


@dataclass
class Pair:
    """dhm's model and the same model in Pinocchio, with the maps between them."""

    model: dhm.Model
    pin_model: Any
    # dhm DOF k is Pinocchio's q[q_index[k]] and v[v_index[k]].
    q_index: np.ndarray
    v_index: np.ndarray
    # Per dhm body: the Pinocchio joint that carries it and the body's placement in that joint's
    # frame (identity for a body on a revolute joint, the fixed joint's placement otherwise).
    body_joint: list[tuple[int, Any]]
    # Per dhm body, the Pinocchio BODY frame of its link; per dhm frame, Pinocchio's: the OP_FRAME
    # added for an operational frame, the BODY frame of a link, the JOINT / FIXED_JOINT of a joint.
    body_frame: list[int]
    frame: list[int]
    # The Pinocchio BODY frame of the URDF root link (dhm's base, or the body on it).
    root_frame: int
    # The URDF text both were read from.
    urdf: str


# Third-party URDFs of the pip package example-robot-data (BSD-3-Clause), under its robots/ folder:
# the 36-DOF ISB human model, UR5, Talos, Unitree G1 (29 DOF and the hands), Solo 12 and Franka
# Panda (two prismatic fingers).
ROBOTS = {
    "isb_human": "human_description/robots/human.urdf",
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "talos": "talos_data/robots/talos_full_v2.urdf",
    "g1": "g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf",
    "solo12": "solo_description/robots/solo12.urdf",
    "panda": "panda_description/urdf/panda.urdf",
}


def robot_urdf(name: str) -> str:
    """The URDF text of a robot of ``ROBOTS`` (the package installs its files under cmeel.prefix)."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.fail("the third-party URDFs come from the pip package `example-robot-data` (scripts/test-all.sh installs it)")
    path = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))) / ROBOTS[name]
    return path.read_text()


def make_pair(model: dhm.Model, urdf: Optional[str] = None, root_joint: Optional[Any] = None) -> Pair:
    """`model` and Pinocchio's model of `urdf`: the URDF dhm imported `model` from, or (None) the
    export of a model built in dhm, which has operational frames only."""
    imported = urdf is not None
    urdf = model.to_urdf() if urdf is None else urdf
    pm = pin.buildModelFromXML(urdf) if root_joint is None else pin.buildModelFromXML(urdf, root_joint)
    assert pm.nv == model.nv + (0 if root_joint is None else 6), "a continuous joint (nq 2 in Pinocchio)?"
    q_index, v_index = [], []
    for name in model.joint_names:
        j = pm.joints[pm.getJointId(name)]
        assert (j.nq, j.nv) == (1, 1), name
        q_index.append(j.idx_q)
        v_index.append(j.idx_v)
    body_frame = [pm.getFrameId(name, pin.BODY) for name in model.body_names]
    # <dhm:frame name link xyz rpy>: the frame's placement in its body (URDF rpy: Rz Ry Rx).
    xml = ET.fromstring(urdf)
    frame_of = {}
    for el in xml:
        if el.tag.startswith("{") and el.tag.endswith("}frame"):
            body_from_frame = pin.SE3(
                pin.rpy.rpyToMatrix(np.array(el.get("rpy").split(), dtype=float)),
                np.array(el.get("xyz").split(), dtype=float),
            )
            bf = pm.getFrameId(el.get("link"), pin.BODY)
            joint_from_frame = pin.SE3(pm.frames[bf].placement) * body_from_frame
            frame = pin.Frame(el.get("name"), pm.frames[bf].parentJoint, bf, joint_from_frame, pin.OP_FRAME)
            frame_of[el.get("name")] = pm.addFrame(frame)
    kinds = model.frame_kinds

    def named(kind: str) -> set[str]:
        return {n for n, k in zip(model.frame_names, kinds) if k == kind}

    assert sorted(frame_of) == sorted(n for n, k in zip(model.frame_names, kinds) if k == "operational")
    # The root link: the one link that is no joint's child.
    # (<robot>'s own <link> and <joint> elements: a <transmission> names joints too.)
    children = {j.find("child").get("link") for j in xml.findall("joint")}
    (root,) = [el.get("name") for el in xml.findall("link") if el.get("name") not in children]
    # An imported model has a frame of every link but a massless root (dhm's base) and of every
    # joint, and of the fixed joint `base_to_<root>` it puts a root link with mass on.
    links = {el.get("name") for el in xml.findall("link")}
    joints = {el.get("name") for el in xml.findall("joint")}
    if imported:
        massive_root = root in model.body_names
        assert named("link") == (links if massive_root else links - {root})
        assert named("joint") == (joints | {f"base_to_{root}"} if massive_root else joints)
    else:
        assert not named("link") and not named("joint")
    frames = []
    for name, kind in zip(model.frame_names, kinds):
        if kind == "operational":
            frames.append(frame_of[name])
        elif kind == "link":
            frames.append(pm.getFrameId(name, pin.BODY))
        elif name == f"base_to_{root}":
            # dhm's joint of the root link is at that link's frame.
            frames.append(pm.getFrameId(root, pin.BODY))
        else:
            (f,) = [i for i, fr in enumerate(pm.frames) if fr.name == name and fr.type in (pin.JOINT, pin.FIXED_JOINT)]
            frames.append(f)
    # Copies: `pm.frames[f].placement` refers into the frame vector, which addFrame reallocates.
    body_joint = [(pm.frames[f].parentJoint, pin.SE3(pm.frames[f].placement)) for f in body_frame]
    root_frame = pm.getFrameId(root, pin.BODY)
    return Pair(
        model,
        pm,
        np.array(q_index),
        np.array(v_index),
        body_joint,
        body_frame,
        frames,
        root_frame,
        urdf,
    )


# Joints welded at an angle [rad] for the second model: bodies on fixed joints in mid-chain (with
# and without mass, on the universe and on a moving joint, at an offset and a rotation), which
# Pinocchio merges into their parent joints.
WELDED = {"lumbar_flex": 0.3, "r_elbow_flex": 1.2, "r_forearm_pro": -0.4, "l_knee_flex": 0.7}


def welded(urdf: str, angles: dict[str, float]) -> str:
    """The URDF with the joints in `angles` made fixed at those angles."""
    root = ET.fromstring(urdf)
    for j in root.iter("joint"):
        if j.get("name") not in angles:
            continue
        axis = np.array(j.find("axis").get("xyz").split(), dtype=float)
        o = j.find("origin")
        r = pin.rpy.rpyToMatrix(np.array(o.get("rpy").split(), dtype=float))
        r = r @ pin.AngleAxis(angles[j.get("name")], axis).matrix()
        o.set("rpy", " ".join(repr(float(x)) for x in pin.rpy.matrixToRpy(r)))
        j.set("type", "fixed")
        for c in list(j):
            if c.tag in ("axis", "limit") or c.tag.endswith("}limits"):
                j.remove(c)
    return ET.tostring(root, encoding="unicode")


def robot_pair(name: str, human_model: dhm.Model, root_joint: Optional[Any] = None) -> Pair:
    """The built-in human, the welded human or a robot of ``ROBOTS``, in dhm and in Pinocchio."""
    if name == "human":
        return make_pair(human_model, root_joint=root_joint)
    if name == "welded":
        urdf = welded(human_model.to_urdf(), WELDED)
        m = dhm.Model.from_urdf(urdf)
        assert m.nv == human_model.nv - len(WELDED)
        return make_pair(m, urdf, root_joint)
    urdf = robot_urdf(name)
    return make_pair(dhm.Model.from_urdf(urdf), urdf, root_joint)


@pytest.fixture(scope="module", params=["human", "welded", *ROBOTS])
def pair(request: pytest.FixtureRequest, human_model: dhm.Model) -> Pair:
    return robot_pair(request.param, human_model)


def swap(x: np.ndarray) -> np.ndarray:
    """[a; b] -> [b; a] along the first axis (6 rows): dhm's angular-first <-> Pinocchio's linear-first."""
    return np.concatenate([x[3:6], x[0:3]])


def rel_err(got: np.ndarray, want: np.ndarray) -> float:
    return float(np.linalg.norm(np.asarray(got) - np.asarray(want)) / max(float(np.linalg.norm(want)), FLOOR))


class Worst:
    """The worst relative error of a comparison and where it happened, and the worst absolute entry."""

    def __init__(self, what: str, tol: float = TOL) -> None:
        self.what = what
        self.tol = tol
        self.err = 0.0
        self.where = ""
        self.abs_err = 0.0

    def add(self, got: np.ndarray, want: np.ndarray, where: str) -> None:
        e = rel_err(got, want)
        if not e <= self.err or not self.where:  # also catches NaN
            self.err, self.where = e, where
        self.abs_err = max(self.abs_err, float(np.max(np.abs(np.asarray(got) - np.asarray(want)))))

    def check(self) -> None:
        print(f"{self.what}: worst relative error {self.err:.2e} ({self.where}); worst absolute entry {self.abs_err:.2e}")
        assert self.err <= self.tol, f"{self.what}: relative error {self.err:.3e} > {self.tol:.0e} at {self.where}"


def random_pose(rng: np.random.Generator) -> np.ndarray:
    x = np.eye(4)
    x[:3, :3] = pin.Quaternion(rng.normal(size=4)).normalized().matrix()
    x[:3, 3] = rng.normal(size=3)
    return x


@dataclass
class State:
    world_from_base: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    fext: np.ndarray


def states(model: dhm.Model, seed: int, n: int = N_STATES) -> Iterator[State]:
    rng = np.random.default_rng(seed)
    lo, hi = model.position_limits()
    lo, hi = np.maximum(lo, -np.pi), np.minimum(hi, np.pi)
    for _ in range(n):
        yield State(
            random_pose(rng),
            rng.uniform(lo, hi),
            rng.normal(size=model.nv),
            rng.normal(size=model.nv),
            10.0 * rng.normal(size=model.nv),
            # [moment N·m; force N] per body.
            rng.normal(size=(model.num_bodies, 6)) * np.r_[1.0, 1.0, 1.0, 10.0, 10.0, 10.0],
        )


def pin_q(p: Pair, q: np.ndarray) -> np.ndarray:
    qp = pin.neutral(p.pin_model)
    qp[p.q_index] = q
    return qp


def pin_v(p: Pair, v: np.ndarray) -> np.ndarray:
    vp = np.zeros(p.pin_model.nv)
    vp[p.v_index] = v
    return vp


def pin_fext(p: Pair, fext: np.ndarray) -> Any:
    """dhm's per-body wrenches as Pinocchio's per-joint forces (joint frame, about its origin)."""
    out = pin.StdVec_Force()
    for _ in range(p.pin_model.njoints):
        out.append(pin.Force.Zero())
    for (joint, joint_from_body), w in zip(p.body_joint, fext):
        out[joint] = out[joint] + joint_from_body.act(pin.Force(w[3:], w[:3]))
    return out


def pin_jacobian(p: Pair, pd: Any, frame: int, reference: Any) -> np.ndarray:
    """Pinocchio's Jacobian of dhm's frame `frame` with rows [angular; linear], columns in dhm's order."""
    return swap(pin.getFrameJacobian(p.pin_model, pd, p.frame[frame], reference))[:, p.v_index]


def set_gravity(p: Pair, world_from_base: np.ndarray) -> None:
    """Pinocchio's gravity in its universe (= dhm's base) axes, linear first."""
    p.pin_model.gravity = pin.Motion(world_from_base[:3, :3].T @ G, np.zeros(3))


def test_the_root_link_is_pinocchios_universe_and_joints_map_one_to_one(pair: Pair) -> None:
    pm, m = pair.pin_model, pair.model
    root = pm.frames[pair.root_frame]
    assert root.parentJoint == 0 and np.array_equal(root.placement.homogeneous, np.eye(4))
    assert sorted(pair.v_index) == list(range(pm.nv)) and pm.njoints == m.nv + 1
    # The first body (the pelvis, a robot's base link) sits on a fixed joint on the base:
    # Pinocchio merges it into the universe.
    assert m.body_names[0] in {"pelvis", "middle_pelvis", "base_link", "panda_link0"}
    assert pair.body_joint[0][0] == 0
    # A body on a revolute joint is that joint's frame; one on a fixed joint is placed in its
    # parent's joint frame by Pinocchio's FIXED_JOINT frame of the same name as dhm's joint. A
    # root link with mass is a dhm body on a fixed joint of its own: on the universe frame.
    fixed = {j.get("name") for j in ET.fromstring(pair.urdf).findall("joint") if j.get("type") == "fixed"}
    merged = set()
    for name, f, (joint, joint_from_body) in zip(m.body_names, pair.body_frame, pair.body_joint):
        previous = pm.frames[pm.frames[f].parentFrame]
        if previous.type == pin.JOINT:
            assert previous.parentJoint == joint and np.array_equal(joint_from_body.homogeneous, np.eye(4)), name
        elif pm.frames[f].parentFrame == 0:
            assert f == pair.root_frame and name == pm.frames[f].name, name
        else:
            assert previous.type == pin.FIXED_JOINT, name
            merged.add(previous.name)
    assert merged == fixed


def test_forward_kinematics_matches_pinocchio(pair: Pair) -> None:
    m, pm = pair.model, pair.pin_model
    d, pd = m.create_data(), pm.createData()
    bodies, frames, base = Worst("FK body poses"), Worst("FK frame poses"), Worst("FK base")
    for i, s in enumerate(states(m, 1)):
        x = s.world_from_base
        dhm.forward_kinematics(m, d, s.q, base=dhm.BaseMotion.fixed(G, world_from_base=x))
        pin.framesForwardKinematics(pm, pd, pin_q(pair, s.q))
        for b, name in enumerate(m.body_names):
            want = x @ pd.oMf[pair.body_frame[b]].homogeneous
            got = d.body_pose(b)
            bodies.add(got[:3, :3], want[:3, :3], f"state {i}, body {name}, rotation")
            bodies.add(got[:3, 3], want[:3, 3], f"state {i}, body {name}, position")
        for f, name in enumerate(m.frame_names):
            want = x @ pd.oMf[pair.frame[f]].homogeneous
            got = dhm.frame_pose(m, d, f)
            frames.add(got[:3, :3], want[:3, :3], f"state {i}, frame {name}, rotation")
            frames.add(got[:3, 3], want[:3, 3], f"state {i}, frame {name}, position")
        got = dhm.BaseMotion.fixed(G, world_from_base=x).world_from_base
        base.add(got, x @ pd.oMf[pair.root_frame].homogeneous, f"state {i}")
    for w in (bodies, frames, base):
        w.check()


def motion_maps(world_from_base: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Twists `[ω; v]` of Pinocchio's universe (dhm's base) in dhm's world: the 6×6 rotation of
    both parts into world axes (LOCAL_WORLD_ALIGNED), and the map of a twist about the base origin
    in base axes to one about the world origin in world axes, `[R ω; R v + p × R ω]` (WORLD)."""
    r, p = world_from_base[:3, :3], world_from_base[:3, 3]
    px = np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])
    return np.kron(np.eye(2), r), np.block([[r, np.zeros((3, 3))], [px @ r, r]])


def test_frame_jacobians_match_pinocchio(pair: Pair) -> None:
    m, pm = pair.model, pair.pin_model
    d, pd = m.create_data(), pm.createData()
    worst = {r: Worst(f"frame Jacobian {r}") for r in ("local", "local_world_aligned", "world")}
    for i, s in enumerate(states(m, 2)):
        x = s.world_from_base
        rr, world_from_base_motion = motion_maps(x)
        base = dhm.BaseMotion.fixed(G, world_from_base=x)
        pin.computeJointJacobians(pm, pd, pin_q(pair, s.q))
        pin.updateFramePlacements(pm, pd)
        for f, name in enumerate(m.frame_names):
            # Pinocchio's rows [linear; angular] -> [angular; linear], its columns -> dhm's q order.
            local = pin_jacobian(pair, pd, f, pin.LOCAL)
            # LOCAL_WORLD_ALIGNED and WORLD: Pinocchio's "world" is the base; dhm's the world.
            aligned = rr @ pin_jacobian(pair, pd, f, pin.LOCAL_WORLD_ALIGNED)
            world = world_from_base_motion @ pin_jacobian(pair, pd, f, pin.WORLD)
            for ref, want in (("local", local), ("local_world_aligned", aligned), ("world", world)):
                got = dhm.frame_jacobian(m, d, s.q, f, reference=ref, base=base)
                worst[ref].add(got, want, f"state {i}, frame {name}")
    for w in worst.values():
        w.check()


def test_frame_velocities_match_pinocchio(pair: Pair) -> None:
    m, pm = pair.model, pair.pin_model
    d, pd = m.create_data(), pm.createData()
    worst = {r: Worst(f"frame velocity {r}") for r in ("local", "local_world_aligned", "world")}
    for i, s in enumerate(states(m, 9)):
        x = s.world_from_base
        rr, world_from_base_motion = motion_maps(x)
        base = dhm.BaseMotion.fixed(G, world_from_base=x)
        pin.forwardKinematics(pm, pd, pin_q(pair, s.q), pin_v(pair, s.v))
        pin.updateFramePlacements(pm, pd)
        for f, name in enumerate(m.frame_names):
            twist = {ref: pin.getFrameVelocity(pm, pd, pair.frame[f], ref).vector for ref in (pin.LOCAL, pin.LOCAL_WORLD_ALIGNED, pin.WORLD)}
            for ref, want in (
                ("local", swap(twist[pin.LOCAL])),
                ("local_world_aligned", rr @ swap(twist[pin.LOCAL_WORLD_ALIGNED])),
                ("world", world_from_base_motion @ swap(twist[pin.WORLD])),
            ):
                got = dhm.frame_velocity(m, d, s.q, s.v, f, reference=ref, base=base)
                worst[ref].add(got, want, f"state {i}, frame {name}")
    for w in worst.values():
        w.check()


def test_rnea_and_nonlinear_effects_match_pinocchio_with_gravity_and_external_wrenches(pair: Pair) -> None:
    m, pm = pair.model, pair.pin_model
    d, pd = m.create_data(), pm.createData()
    tau_w, nle_w = Worst("RNEA"), Worst("nonlinear effects")
    for i, s in enumerate(states(m, 3)):
        base = dhm.BaseMotion.fixed(G, world_from_base=s.world_from_base)
        set_gravity(pair, s.world_from_base)
        qp, vp, fp = pin_q(pair, s.q), pin_v(pair, s.v), pin_fext(pair, s.fext)
        want = pin.rnea(pm, pd, qp, vp, pin_v(pair, s.a), fp)[pair.v_index]
        tau_w.add(dhm.rnea(m, d, s.q, s.v, s.a, base=base, fext=s.fext), want, f"state {i}")
        # dhm's b includes the external wrenches: Pinocchio's RNEA at a = 0 (its nonLinearEffects has no fext).
        want = pin.rnea(pm, pd, qp, vp, np.zeros(pm.nv), fp)[pair.v_index]
        nle_w.add(dhm.nonlinear_effects(m, d, s.q, s.v, base=base, fext=s.fext), want, f"state {i}")
    tau_w.check()
    nle_w.check()


def test_aba_matches_pinocchio_with_gravity_and_external_wrenches(pair: Pair) -> None:
    m, pm = pair.model, pair.pin_model
    d, pd = m.create_data(), pm.createData()
    worst = Worst("ABA")
    for i, s in enumerate(states(m, 4)):
        base = dhm.BaseMotion.fixed(G, world_from_base=s.world_from_base)
        set_gravity(pair, s.world_from_base)
        qp, vp, tp = pin_q(pair, s.q), pin_v(pair, s.v), pin_v(pair, s.tau)
        want = pin.aba(pm, pd, qp, vp, tp, pin_fext(pair, s.fext))[pair.v_index]
        worst.add(dhm.aba(m, d, s.q, s.v, s.tau, base=base, fext=s.fext), want, f"state {i}")
    worst.check()


def test_crba_matches_pinocchio(pair: Pair) -> None:
    m, pm = pair.model, pair.pin_model
    d, pd = m.create_data(), pm.createData()
    worst = Worst("CRBA")
    for i, s in enumerate(states(m, 5)):
        mp = pin.crba(pm, pd, pin_q(pair, s.q))
        # Pinocchio documents only the upper triangle as filled: symmetrise from it.
        mp = np.triu(mp) + np.triu(mp, 1).T
        worst.add(dhm.crba(m, d, s.q), mp[np.ix_(pair.v_index, pair.v_index)], f"state {i}")
    worst.check()


def test_centre_of_mass_and_energies_match_pinocchio(pair: Pair) -> None:
    m, pm = pair.model, pair.pin_model
    d, pd = m.create_data(), pm.createData()
    # Pinocchio's totals (mass, centre of mass, potential energy) leave out the universe's inertia,
    # where its parser merged the links welded to the base (the pelvis): added back here.
    welded = pm.inertias[0]
    assert welded.mass > 0.0
    com, ke, pe = Worst("centre of mass"), Worst("kinetic energy"), Worst("potential energy")
    for i, s in enumerate(states(m, 6)):
        x = s.world_from_base
        base = dhm.BaseMotion.fixed(G, world_from_base=x)
        qp = pin_q(pair, s.q)
        c, mass = dhm.center_of_mass(m, d, s.q, base=base)
        moving = pin.computeTotalMass(pm)
        c_base = (moving * pin.centerOfMass(pm, pd, qp) + welded.mass * welded.lever) / (moving + welded.mass)
        com.add(c, x[:3, :3] @ c_base + x[:3, 3], f"state {i}")
        com.add(np.array([mass]), np.array([moving + welded.mass]), "total mass")
        ke.add(
            np.array([dhm.kinetic_energy(m, d, s.q, s.v, base=base)]),
            np.array([pin.computeKineticEnergy(pm, pd, qp, pin_v(pair, s.v))]),
            f"state {i}",
        )
        # -Σ m gᵀc: Pinocchio's in base coordinates (gravity Rᵀg), dhm's in the world's, which
        # adds -M gᵀp for the base's position p.
        set_gravity(pair, x)
        g_base = x[:3, :3].T @ G
        want = pin.computePotentialEnergy(pm, pd, qp) - welded.mass * g_base @ welded.lever - mass * G @ x[:3, 3]
        pe.add(np.array([dhm.potential_energy(m, d, s.q, G, base=base)]), np.array([want]), f"state {i}")
    for w in (com, ke, pe):
        w.check()


@pytest.fixture(scope="module", params=["human", *ROBOTS])
def floating(request: pytest.FixtureRequest, human_model: dhm.Model) -> Pair:
    """A model on a free-flyer root joint: a moving base whose motion is the joint's (q, v, a)."""
    return robot_pair(request.param, human_model, pin.JointModelFreeFlyer())


def moving_base(rng: np.random.Generator, x: np.ndarray) -> tuple[dhm.BaseMotion, np.ndarray, np.ndarray, np.ndarray]:
    """A random moving base for dhm and the same as Pinocchio's free flyer (q, v, a)."""
    # Pinocchio's free-flyer v and a are the base's twist and its derivative in base axes,
    # linear first: dhm's BaseMotion velocity and acceleration reordered, less gravity, which dhm
    # folds in (-Rᵀg) and Pinocchio adds from model.gravity (world axes here).
    v_ff, a_ff = rng.normal(size=6), rng.normal(size=6)
    gravity_in_base = np.r_[0.0, 0.0, 0.0, x[:3, :3].T @ G]
    base = dhm.BaseMotion(world_from_base=x, velocity=swap(v_ff), acceleration=swap(a_ff) - gravity_in_base)
    q_ff = pin.SE3ToXYZQUAT(pin.SE3(x[:3, :3], x[:3, 3]))  # [p; quaternion x y z w]
    return base, q_ff, v_ff, a_ff


def test_rnea_and_aba_on_a_moving_base_match_pinocchio_with_a_free_flyer(floating: Pair) -> None:
    m, pm = floating.model, floating.pin_model
    d, pd = m.create_data(), pm.createData()
    pm.gravity = pin.Motion(G, np.zeros(3))
    rng = np.random.default_rng(7)
    tau_w, ddq_w = Worst("RNEA, moving base"), Worst("ABA, moving base", TOL_SOLVED)
    for i, s in enumerate(states(m, 8)):
        base, q_ff, v_ff, a_ff = moving_base(rng, s.world_from_base)
        qp, vp, fp = pin_q(floating, s.q), pin_v(floating, s.v), pin_fext(floating, s.fext)
        qp[:7], vp[:6] = q_ff, v_ff
        ap = pin_v(floating, s.a)
        ap[:6] = a_ff
        want = pin.rnea(pm, pd, qp, vp, ap, fp)[floating.v_index]
        tau_w.add(dhm.rnea(m, d, s.q, s.v, s.a, base=base, fext=s.fext), want, f"state {i}")
        # Pinocchio's ABA would solve for the base's acceleration too; with the base's prescribed,
        # the joints obey M_jj ddq = tau - rnea(q, v, [a_base; 0], fext)_j (Pinocchio's CRBA and RNEA).
        # A reference solved from the mass matrix carries its condition number: TOL_SOLVED.
        ab = np.zeros(pm.nv)
        ab[:6] = a_ff
        rhs = pin_v(floating, s.tau) - pin.rnea(pm, pd, qp, vp, ab, fp)
        mj = pin.crba(pm, pd, qp)
        mj = (np.triu(mj) + np.triu(mj, 1).T)[np.ix_(floating.v_index, floating.v_index)]
        want = np.linalg.solve(mj, rhs[floating.v_index])
        ddq_w.add(dhm.aba(m, d, s.q, s.v, s.tau, base=base, fext=s.fext), want, f"state {i}")
    tau_w.check()
    ddq_w.check()


# A chain whose joint `elbow` is named `upper`, as its parent link, and a `<dhm:frame>` named as a
# link: frames of one name and different kinds, which Pinocchio also allows.
CLASH = """<robot name="clash" xmlns:dhm="https://github.com/dhm-rs/dhm/urdf">
  <link name="world"/>
  <link name="upper"><inertial><origin xyz="0.2 0 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.15 0 0"/><mass value="1"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="tool"/>
  <joint name="shoulder" type="continuous"><parent link="world"/><child link="upper"/><origin xyz="0 0 1"/><axis xyz="0 0 1"/></joint>
  <joint name="upper" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/></joint>
  <joint name="mount" type="fixed"><parent link="fore"/><child link="tool"/><origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <dhm:frame name="tool" link="tool" xyz="0 0.05 0" rpy="0 0 0"/>
</robot>"""


def test_frames_of_one_name_are_told_apart_by_kind(rng: np.random.Generator) -> None:
    from dhm.errors import DataError

    m = dhm.Model.from_urdf(CLASH)
    pm = pin.buildModelFromXML(CLASH)
    with pytest.raises(DataError, match="frame 'upper'.*link.*joint"):
        m.frame_id("upper")
    d = m.create_data()
    with pytest.raises(DataError, match="'upper'"):
        dhm.frame_pose(m, d, "upper")
    with pytest.raises(DataError, match="kind"):
        m.frame_id("upper", "body")
    # The operational frame takes its name; the link frame is there by kind.
    assert m.frame_kinds[m.frame_id("tool")] == "operational"
    assert m.frame_kinds[m.frame_id("tool", "link")] == "link"
    pd = pm.createData()
    q, v = rng.uniform(-2, 2, size=2), rng.normal(size=2)
    # dhm's q order is its DOF order; Pinocchio's is the same chain's.
    assert m.joint_names == [pm.names[1], pm.names[2]] == ["shoulder", "upper"]
    pin.forwardKinematics(pm, pd, np.r_[np.cos(q[0]), np.sin(q[0]), q[1]], v)
    pin.updateFramePlacements(pm, pd)
    dhm.forward_kinematics(m, d, q)
    for kind, pin_type in (("link", pin.BODY), ("joint", pin.JOINT)):
        f, pf = m.frame_id("upper", kind), pm.getFrameId("upper", pin_type)
        assert np.abs(dhm.frame_pose(m, d, f) - pd.oMf[pf].homogeneous).max() < 1e-14, kind
        twist = swap(pin.getFrameVelocity(pm, pd, pf, pin.LOCAL_WORLD_ALIGNED).vector)
        assert np.abs(dhm.frame_velocity(m, d, q, v, f) - twist).max() < 1e-14, kind
    # The link `upper` and the joint `upper` are different frames: the joint sits at the elbow.
    elbow = dhm.frame_pose(m, d, m.frame_id("upper", "joint"))[:3, 3]
    assert abs(np.linalg.norm(elbow - dhm.frame_pose(m, d, m.frame_id("upper", "link"))[:3, 3]) - 0.4) < 1e-14
