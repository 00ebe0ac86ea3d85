use glam::Vec2;
use ldl_ik::*;
#[test]
fn drag() {
    for dir in [
        "www/models/ours",
        "/work/exp/long4d",
        "/work/exp/goal-p-jl-4d",
    ] {
        let bytes = std::fs::read(format!("{dir}/p-jl-4d.safetensors")).unwrap();
        let solver = Solver::from_bytes(&bytes, None).unwrap();
        let task = solver.task().clone();
        let obs: Vec<Circle> = [
            [1.356, -1.345, 0.420],
            [-0.600, 1.450, 0.400],
            [-1.250, -0.700, 0.400],
            [0.350, -1.450, 0.400],
        ]
        .iter()
        .map(|o| Circle {
            center: Vec2::new(o[0], o[1]),
            radius: o[2],
        })
        .collect();
        let at = |k: usize| {
            let a = std::f32::consts::TAU * k as f32 / 60.0;
            Vec2::new(0.9 + a.cos(), 0.9 + a.sin())
        };
        let mut prev = solver
            .solve(&task.problem(at(0), &obs).unwrap())
            .unwrap()
            .theta;
        let (mut flips, mut miss) = (0, 0);
        for k in 1..=60 {
            let pr = task.problem(at(k), &obs).unwrap();
            let s = solve_near(&solver, &pr, &prev, None).unwrap();
            flips += usize::from(joint_change(&prev, &s.theta) > JUMP_RAD);
            miss += usize::from(!s.outcome.success(REACH_M));
            prev = s.theta;
        }
        println!("{dir}: {flips} flips, {miss} misses");
    }
}
