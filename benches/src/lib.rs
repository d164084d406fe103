//! Shared set-up for kinetik's criterion benchmarks (the benches live in `benches/benches/`):
//! the built-in arms with one pose goal each and seeded reachable targets, so every bench and
//! the `kinetik compare` harness time the same problems; and the same arms loaded from URDF
//! files written the way real descriptions are (fixed flange and tool frames), with the NAO-like
//! and G1-like humanoids' four pose goals.

use kinetik_core::nalgebra::Isometry3;
use kinetik_core::sampling::reachable_targets;
use kinetik_core::{Goal, GoalId, Problem, rigs};

/// A pose problem on a built-in arm with targets to cycle through.
pub struct ArmCase {
    /// Rig name.
    pub name: &'static str,
    /// The problem (one pose goal on the tip).
    pub problem: Problem,
    /// The goal to move.
    pub goal: GoalId,
    /// Reachable targets (FK of seeded samples within the limits).
    pub targets: Vec<Isometry3<f64>>,
    /// The start: the zero pose clipped into the limits.
    pub q0: Vec<f64>,
}

/// The Panda-like and UR5-like arms with `count` targets each (seed 2026).
pub fn arm_cases(count: usize) -> Vec<ArmCase> {
    [("panda", rigs::panda()), ("ur5", rigs::ur5())]
        .into_iter()
        .map(|(name, rig)| {
            let tip = rig.link_id(rigs::TIP).expect("built-in rigs have a tip");
            let mut problem = Problem::new(rig.clone());
            let goal = problem.add_goal(Goal::pose(tip, Isometry3::identity())).expect("valid goal");
            let targets = reachable_targets(&rig, problem.bounds(), tip, count, 2026);
            ArmCase { name, problem, goal, targets, q0: rig.zero_pose() }
        })
        .collect()
}

/// The URDF test files (`crates/kinetik-urdf/tests/data`), by name.
pub fn urdf_file(name: &str) -> String {
    format!("{}/../crates/kinetik-urdf/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The Panda, UR5 and xArm7-like URDFs, base to tool frame, with `count` pose targets each (seed
/// 2026): the descriptions issue 14's speed targets are stated on.
pub fn urdf_arm_cases(count: usize) -> Vec<ArmCase> {
    [
        ("panda-urdf", "panda.urdf", "panda_link0", "panda_hand_tcp"),
        ("ur5-urdf", "ur5.urdf", "base_link", "tool0"),
        ("xarm7-urdf", "xarm7_like.urdf", "link_base", "link_tcp"),
    ]
    .into_iter()
    .map(|(name, file, base, tip)| {
        let urdf = kinetik::urdf::load_file(urdf_file(file), &Default::default()).expect("a test URDF");
        let rig = urdf.chain(base, tip).expect("its chain");
        let link = rig.link_id(tip).expect("the tip");
        let mut problem = Problem::new(rig.clone());
        let goal = problem.add_goal(Goal::pose(link, Isometry3::identity())).expect("valid goal");
        let targets = reachable_targets(&rig, problem.bounds(), link, count, 2026);
        ArmCase { name, problem, goal, targets, q0: rig.zero_pose() }
    })
    .collect()
}

/// The NAO-like humanoid URDF with pose goals on both grippers and both soles.
pub fn nao_problem() -> Problem {
    four_pose_problem("nao_like.urdf", "torso", ["l_gripper", "r_gripper", "l_sole", "r_sole"])
}

/// The Unitree-G1-like humanoid URDF (29 DOF, all on the goal chains; 13 fixed joints) with pose
/// goals on both hands and both soles, chains from the pelvis.
pub fn g1_problem() -> Problem {
    four_pose_problem("g1_like.urdf", "pelvis", ["left_hand_point", "right_hand_point", "left_sole", "right_sole"])
}

/// The G1-like humanoid with Unitree's Dex3-1 hands (43 DOF, 57 links) with pose goals on both
/// index fingers' distal links and both soles: 33 joints on the goal chains, issue 14's humanoid
/// size (the thumbs and middle fingers are off the chains).
pub fn g1_dex3_problem() -> Problem {
    four_pose_problem(
        "g1_dex3_like.urdf",
        "pelvis",
        ["left_hand_index_1_link", "right_hand_index_1_link", "left_sole", "right_sole"],
    )
}

fn four_pose_problem(file: &str, base: &str, tips: [&str; 4]) -> Problem {
    let urdf = kinetik::urdf::load_file(urdf_file(file), &Default::default()).expect("a test URDF");
    let rig = urdf.chains(base, &tips).expect("its chains");
    let mut p = Problem::new(rig.clone());
    for t in tips {
        p.add_goal(Goal::pose(rig.link_id(t).expect("a tip"), Isometry3::identity())).expect("valid goal");
    }
    p
}
