use glam::Vec2;
use ldl_ik::*;
/// 2-link IK: links a (from origin) and b, target g: (absolute angle of link a, relative bend β) for both elbows.
fn two_link(a: f32, b: f32, g: Vec2) -> Vec<(f32, f32)> {
    let d2 = g.length_squared();
    let c = (d2 - a * a - b * b) / (2.0 * a * b);
    if !(-1.0..=1.0).contains(&c) {
        return vec![];
    }
    let beta = c.acos();
    [beta, -beta]
        .iter()
        .map(|&be| (g.y.atan2(g.x) - (b * be.sin()).atan2(a + b * be.cos()), be))
        .collect()
}
fn face_poses(arm: &Arm, lim: f32, g: Vec2) -> Vec<[f32; 3]> {
    let [l0, l1, l2] = arm.lengths;
    let mut out = vec![];
    for c in [lim, -lim] {
        // θ2 = c: links 1+2 rigid
        let v = Vec2::new(l1 + l2 * c.cos(), l2 * c.sin());
        let (len, al) = (v.length(), v.y.atan2(v.x));
        for (a, be) in two_link(l0, len, g) {
            out.push([a, be - al, c]);
        }
        // θ1 = c: links 0+1 rigid
        let v = Vec2::new(l0 + l1 * c.cos(), l1 * c.sin());
        let (len, al) = (v.length(), v.y.atan2(v.x));
        for (a, be) in two_link(len, l2, g) {
            out.push([a - al, c, be + al - c]);
        }
        // θ0 = c
        let p1 = l0 * Vec2::new(c.cos(), c.sin());
        let gl = Vec2::from_angle(-c).rotate(g - p1);
        for (a, be) in two_link(l1, l2, gl) {
            out.push([c, a, be]);
        }
    }
    out.into_iter()
        .map(|t| {
            t.map(|x| {
                let mut y = x;
                while y > std::f32::consts::PI {
                    y -= std::f32::consts::TAU;
                }
                while y < -std::f32::consts::PI {
                    y += std::f32::consts::TAU;
                }
                y
            })
        })
        .collect()
}
#[test]
fn face() {
    for (name, seed) in [
        ("p-jl-4s", 5146u64),
        ("p-jl-shelf-arm", 5182),
        ("p-jl-shelf-arm", 5005),
    ] {
        let bytes = std::fs::read(format!("www/models/ours/{name}.safetensors")).unwrap();
        let solver = Solver::from_bytes(&bytes, None).unwrap();
        let task = solver.task().clone();
        let lim = task.joint_limit().unwrap();
        let inst = sample_path(&task, solver.arm(), 200, seed);
        let probs: Vec<Problem> = inst.iter().map(|i| i.problem.clone()).collect();
        // sanity: face poses reach
        let t0 = face_poses(solver.arm(), lim, probs[86].goal);
        for t in &t0 {
            assert!(
                (solver.arm().end_effector(t) - probs[86].goal).length() < 1e-4,
                "{t:?}"
            );
        }
        let rows = encode_batch(&task, &probs).unwrap();
        let raw = solver.forward_raw(&rows).unwrap();
        let n = probs.len();
        let heads = raw.len() / n / 3;
        let quick = RefineOptions::default().without_restarts();
        for with_face in [false, true] {
            let mut cands: Vec<Vec<[f32; 3]>> = vec![];
            for t in 0..n {
                let mut v = vec![];
                let mut starts = vec![];
                for h in 0..heads {
                    let th: [f32; 3] = raw[(t * heads + h) * 3..][..3].try_into().unwrap();
                    starts.push(th);
                    starts.push(mirrored(&th, probs[t].goal));
                }
                if with_face {
                    starts.extend(face_poses(solver.arm(), lim, probs[t].goal));
                }
                for s in starts {
                    let r = refine(&task, solver.arm(), &probs[t], &[s], &quick).unwrap();
                    if r.success {
                        v.push(r.theta);
                    }
                }
                cands.push(v);
            }
            let inf = (usize::MAX, f32::INFINITY);
            let mut cost: Vec<(usize, f32)> = cands[0].iter().map(|_| (0, 0.0)).collect();
            for t in 1..n {
                let mut next = vec![inf; cands[t].len()];
                for (c, th) in cands[t].iter().enumerate() {
                    for (p, ph) in cands[t - 1].iter().enumerate() {
                        if cost[p].0 == usize::MAX {
                            continue;
                        }
                        let d = joint_change(ph, th);
                        let v = (cost[p].0 + usize::from(d > JUMP_RAD), cost[p].1 + d);
                        if v < next[c] {
                            next[c] = v;
                        }
                    }
                }
                cost = next;
            }
            let best = cost
                .iter()
                .cloned()
                .fold(inf, |a, b| if b < a { b } else { a });
            println!("{name} seed {seed} face {with_face}: {} jumps, motion {:.2}, cands/waypoint avg {:.1}", best.0, best.1, cands.iter().map(|v| v.len()).sum::<usize>() as f32 / n as f32);
        }
    }
}
