//! The golden fixture: the inputs fed to every committed model and what native code computes
//! on them (network outputs, forward kinematics, penalties), in one compact binary file.
//!
//! Layout of `tests/fixtures/golden.bin`: the 8-byte magic `LDLGOLD1`, a little-endian `u32`
//! header length, the JSON header (one [`CaseHeader`] per model, with the SHA-256 of the model
//! file), then for each model its sections as little-endian `f32`, in the order of [`SECTIONS`].

use std::f32::consts::{FRAC_PI_2, PI};
use std::sync::OnceLock;

use candle_core::{Device, Tensor};
use glam::Vec2;
use ldl_ik::{
    constraint_values, constraint_values_tensor, decode, encode, selection_score, Arm, Circle,
    Constraints, Obstacle, Problem, Solver, Task, TaskId, COORD_LIMIT, DOF, INPUT_DIM,
    MAX_OBSTACLES,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::models::ModelFile;

/// The one command that regenerates the fixture.
pub const REGENERATE: &str = "LDL_IK_BLESS=1 cargo test --release --test golden";
/// The fixture file, from the repository root.
pub const FIXTURE_PATH: &str = "tests/fixtures/golden.bin";
const MAGIC: &[u8; 8] = b"LDLGOLD1";
const FORMAT: &str = "ldl-ik-golden/1";

/// Sampler seed of the fixture's random instances and angle vectors.
const SEED: u64 = 0x601D_F1C5;
/// Rows per group: random instances, then the four groups of awkward cases.
const RANDOM_ROWS: usize = 320;
const GROUP_ROWS: usize = 64;
/// Distance (radians) of the near-limit angles from the limit.
const LIMIT_STEP: f32 = 1e-3;

/// The sections of one case, in file order.
pub const SECTIONS: [&str; 8] = [
    "rows",
    "angles",
    "angle_rows",
    "raw",
    "selected",
    "margins",
    "kinematics",
    "penalties",
];

/// Below this selection-score gap (metres plus weighted violation) between the best and the
/// second-best head, a build may pick either one: angles within 1e-5 rad move a score by less.
pub const TIE_MARGIN: f32 = 1e-3;

/// What one model's case says about itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseHeader {
    /// The model file, from the repository root.
    pub path: String,
    /// SHA-256 of the model file's bytes when the fixture was made.
    pub sha256: String,
    /// The model's task.
    pub task: TaskId,
    /// Hypotheses per row.
    pub heads: usize,
    /// Constraint values per angle vector.
    pub constraints: usize,
    /// Row groups in order: name and count.
    pub groups: Vec<(String, usize)>,
    /// Angle vectors.
    pub angles: usize,
}

impl CaseHeader {
    fn rows(&self) -> usize {
        self.groups.iter().map(|(_, n)| n).sum()
    }

    /// The group of row `row`.
    fn group_of(&self, mut row: usize) -> &str {
        for (name, n) in &self.groups {
            if row < *n {
                return name;
            }
            row -= n;
        }
        "?"
    }

    /// Values per entry of each section, and entries (rows or angle vectors) of each.
    fn layout(&self) -> [(usize, usize); 8] {
        let (n, m) = (self.rows(), self.angles);
        [
            (INPUT_DIM, n),
            (DOF, m),
            (INPUT_DIM, m),
            (self.heads * DOF, n),
            (DOF, n),
            (1, n),
            (2 * DOF, m),
            (self.constraints, m),
        ]
    }
}

/// The values the native build computes from a case's inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Outputs {
    /// Every head of the network on every row: `rows × heads × DOF` radians.
    pub raw: Vec<f32>,
    /// The chosen hypothesis per row (`Solver::forward`): `rows × DOF` radians.
    pub selected: Vec<f32>,
    /// Per row, how much worse the second-best head scores than the chosen one
    /// (`f32::MAX` for one head); not compared, it marks near-ties (see [`TIE_MARGIN`]).
    pub margins: Vec<f32>,
    /// p1, p2, end effector as `x, y` per angle vector: `angles × 2·DOF` metres.
    pub kinematics: Vec<f32>,
    /// Constraint values in multiplier order per angle vector: `angles × constraints`.
    pub penalties: Vec<f32>,
}

/// One model's inputs and outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// What the case says about itself.
    pub header: CaseHeader,
    /// Encoded rows fed to the network: `rows × INPUT_DIM`.
    pub rows: Vec<f32>,
    /// Joint angle vectors (radians): `angles × DOF`.
    pub angles: Vec<f32>,
    /// The problem each angle vector's penalties are taken on, encoded: `angles × INPUT_DIM`.
    pub angle_rows: Vec<f32>,
    /// What native code computed.
    pub out: Outputs,
}

impl Case {
    fn sections(&self) -> [&Vec<f32>; 8] {
        [
            &self.rows,
            &self.angles,
            &self.angle_rows,
            &self.out.raw,
            &self.out.selected,
            &self.out.margins,
            &self.out.kinematics,
            &self.out.penalties,
        ]
    }

    fn sections_mut(&mut self) -> [&mut Vec<f32>; 8] {
        [
            &mut self.rows,
            &mut self.angles,
            &mut self.angle_rows,
            &mut self.out.raw,
            &mut self.out.selected,
            &mut self.out.margins,
            &mut self.out.kinematics,
            &mut self.out.penalties,
        ]
    }
}

/// The whole fixture: one case per committed model.
#[derive(Clone, Debug, PartialEq)]
pub struct Golden {
    /// In the order of [`super::models::MODELS`].
    pub cases: Vec<Case>,
}

#[derive(Serialize, Deserialize)]
struct Header {
    format: String,
    regenerate: String,
    cases: Vec<CaseHeader>,
}

impl Golden {
    /// The fixture file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let header = Header {
            format: FORMAT.to_owned(),
            regenerate: REGENERATE.to_owned(),
            cases: self.cases.iter().map(|c| c.header.clone()).collect(),
        };
        let json = serde_json::to_vec(&header).expect("invariant: the header serialises");
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&(json.len() as u32).to_le_bytes());
        out.extend_from_slice(&json);
        for case in &self.cases {
            for section in case.sections() {
                out.extend(section.iter().flat_map(|v| v.to_le_bytes()));
            }
        }
        out
    }

    /// Parses a fixture file, checking every section's length.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            return Err("not a golden fixture (bad magic)".into());
        }
        let n = u32::from_le_bytes(bytes[8..12].try_into().expect("invariant: 4 bytes")) as usize;
        let json = bytes
            .get(12..12 + n)
            .ok_or_else(|| format!("header of {n} bytes runs past the end"))?;
        let header: Header =
            serde_json::from_slice(json).map_err(|e| format!("bad fixture header: {e}"))?;
        if header.format != FORMAT {
            return Err(format!("format {:?}, expected {FORMAT:?}", header.format));
        }
        let mut rest = &bytes[12 + n..];
        let mut cases = Vec::new();
        for h in header.cases {
            let mut case = Case {
                header: h.clone(),
                rows: Vec::new(),
                angles: Vec::new(),
                angle_rows: Vec::new(),
                out: Outputs {
                    raw: Vec::new(),
                    selected: Vec::new(),
                    margins: Vec::new(),
                    kinematics: Vec::new(),
                    penalties: Vec::new(),
                },
            };
            for ((width, count), (name, section)) in h
                .layout()
                .into_iter()
                .zip(SECTIONS.iter().zip(case.sections_mut()))
            {
                let len = 4 * width * count;
                if rest.len() < len {
                    return Err(format!("{}: section {name} is truncated", h.path));
                }
                *section = rest[..len]
                    .chunks_exact(4)
                    .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                    .collect();
                rest = &rest[len..];
            }
            cases.push(case);
        }
        if !rest.is_empty() {
            return Err(format!("{} trailing bytes", rest.len()));
        }
        Ok(Self { cases })
    }
}

/// The committed fixture. Natively it is read from disk, or, with `LDL_IK_BLESS=1`,
/// regenerated from the models and written there first; wasm embeds the committed file.
pub fn committed() -> &'static Golden {
    static COMMITTED: OnceLock<Golden> = OnceLock::new();
    COMMITTED.get_or_init(|| {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(FIXTURE_PATH);
            if std::env::var_os("LDL_IK_BLESS").is_some() {
                let fresh = generate(super::models::MODELS).expect("generating the fixture");
                std::fs::create_dir_all(path.parent().expect("invariant: a parent"))
                    .expect("creating tests/fixtures");
                let bytes = fresh.to_bytes();
                std::fs::write(&path, &bytes).expect("writing the fixture");
                report!(
                    "blessed {FIXTURE_PATH}: {} models, {} bytes",
                    fresh.cases.len(),
                    bytes.len()
                );
                return fresh;
            }
            let bytes = std::fs::read(&path).unwrap_or_else(|e| {
                panic!("cannot read {FIXTURE_PATH} ({e}); make it with `{REGENERATE}`")
            });
            Golden::from_bytes(&bytes).unwrap_or_else(|e| panic!("{FIXTURE_PATH}: {e}"))
        }
        #[cfg(target_arch = "wasm32")]
        {
            let bytes = include_bytes!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/tests/fixtures/golden.bin"
            ));
            Golden::from_bytes(bytes).unwrap_or_else(|e| panic!("{FIXTURE_PATH}: {e}"))
        }
    })
}

/// Regenerates the whole fixture from `models`: inputs and outputs.
pub fn generate(models: &[ModelFile<'_>]) -> Result<Golden, String> {
    let cases = models
        .iter()
        .map(|file| {
            let solver = load(file)?;
            let inputs = Inputs::for_task(solver.task(), solver.arm());
            evaluate(file, &solver, inputs)
        })
        .collect::<Result<_, _>>()?;
    Ok(Golden { cases })
}

/// Recomputes the outputs of `fixture`'s own inputs with `models` (matched by position).
pub fn reevaluate(fixture: &Golden, models: &[ModelFile<'_>]) -> Result<Golden, String> {
    if fixture.cases.len() != models.len() {
        return Err(format!(
            "the fixture has {} models, the build embeds {}",
            fixture.cases.len(),
            models.len()
        ));
    }
    let cases = fixture
        .cases
        .iter()
        .zip(models)
        .map(|(case, file)| {
            let solver = load(file)?;
            let inputs = Inputs {
                groups: case.header.groups.clone(),
                rows: case.rows.clone(),
                angles: case.angles.clone(),
                angle_rows: case.angle_rows.clone(),
            };
            evaluate(file, &solver, inputs)
        })
        .collect::<Result<_, _>>()?;
    Ok(Golden { cases })
}

/// Loads a model file, naming it in the error.
pub fn load(file: &ModelFile<'_>) -> Result<Solver, String> {
    Solver::from_bytes(file.bytes, None).map_err(|e| format!("{}: {e}", file.path))
}

/// The inputs of one case.
#[derive(Clone, Debug)]
struct Inputs {
    groups: Vec<(String, usize)>,
    rows: Vec<f32>,
    angles: Vec<f32>,
    angle_rows: Vec<f32>,
}

impl Inputs {
    /// The fixture's inputs for a task: random instances, workspace edges, unreachable goals,
    /// overlapping obstacles and goals reached at the joint limits; angle vectors at, just
    /// inside and just outside the limits, random ones and special ones, each with a problem.
    fn for_task(task: &Task, arm: &Arm) -> Self {
        let instances = task.sample_many(arm, RANDOM_ROWS, SEED);
        let obstacles_of = |k: usize| instances[k % RANDOM_ROWS].problem.obstacles.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(SEED ^ 0xA11);
        let reach = arm.reach();
        let limit = task.joint_range;
        let mut groups = Vec::new();
        let mut problems: Vec<Problem> = Vec::new();
        let mut push = |name: &str, ps: Vec<Problem>| {
            groups.push((name.to_owned(), ps.len()));
            problems.extend(ps);
        };

        push(
            "random",
            instances.iter().map(|i| i.problem.clone()).collect(),
        );
        let ring = |radii: [f32; 4]| -> Vec<Problem> {
            (0..GROUP_ROWS)
                .map(|k| Problem {
                    goal: directions()[k % 16] * radii[k / 16],
                    obstacles: obstacles_of(k),
                })
                .collect()
        };
        push(
            "workspace-edge",
            ring([2e-3, reach - 0.05, reach - 1e-3, reach]),
        );
        push(
            "unreachable",
            ring([reach + 1e-3, reach + 0.5, 2.0 * reach, COORD_LIMIT - 0.01]),
        );
        push(
            "overlapping-obstacles",
            overlapping(task, &instances, &mut rng),
        );
        push(
            "limit-boundary",
            limit_combos([-limit, -(limit - LIMIT_STEP), limit - LIMIT_STEP, limit])
                .iter()
                .enumerate()
                .map(|(k, theta)| Problem {
                    goal: arm.end_effector(theta),
                    obstacles: obstacles_of(k),
                })
                .collect(),
        );
        let rows = problems
            .iter()
            .flat_map(|p| encode(task, p).expect("invariant: at most four obstacles"))
            .collect();

        let mut angles = limit_combos([
            -(limit + LIMIT_STEP),
            -limit,
            limit - LIMIT_STEP,
            limit + LIMIT_STEP,
        ]);
        angles.extend(
            (0..64).map(|_| std::array::from_fn(|_| rng.random_range(-2.0 * PI..2.0 * PI))),
        );
        angles.extend([
            [0.0; DOF],
            [FRAC_PI_2; DOF],
            [PI, 0.0, 0.0],
            [-PI, PI, -PI],
            [limit; DOF],
            [-limit; DOF],
            [1e-7, -1e-7, 0.0],
            [2.0 * PI, -2.0 * PI, 0.0],
        ]);
        // A goal near where the angles reach keeps the position term small, so 1e-6 is a
        // meaningful bound on it; the instance's obstacles give both penalty branches.
        let angle_rows = angles
            .iter()
            .enumerate()
            .flat_map(|(k, theta)| {
                let nearby: [f32; DOF] =
                    std::array::from_fn(|j| theta[j] + rng.random_range(-0.05..0.05));
                let problem = Problem {
                    goal: arm.end_effector(&nearby),
                    obstacles: obstacles_of(k),
                };
                encode(task, &problem).expect("invariant: at most four obstacles")
            })
            .collect();
        Self {
            groups,
            rows,
            angles: angles.iter().flatten().copied().collect(),
            angle_rows,
        }
    }
}

/// 16 unit directions built from integer vectors with correctly rounded operations only, so
/// every target computes the same bits (sin and cos may differ by an ulp between libms).
fn directions() -> [Vec2; 16] {
    let v = [
        (1, 0),
        (2, 1),
        (1, 1),
        (1, 2),
        (0, 1),
        (-1, 2),
        (-1, 1),
        (-2, 1),
        (-1, 0),
        (-2, -1),
        (-1, -1),
        (-1, -2),
        (0, -1),
        (1, -2),
        (1, -1),
        (2, -1),
    ];
    v.map(|(x, y)| Vec2::new(x as f32, y as f32).normalize())
}

/// Every combination of `values` for the three joints (64 for four values).
fn limit_combos(values: [f32; 4]) -> Vec<[f32; DOF]> {
    (0..64)
        .map(|k| [values[k % 4], values[(k / 4) % 4], values[k / 16]])
        .collect()
}

/// Problems whose obstacles overlap one another, the base or the goal: the task's static
/// obstacles plus a cluster of circles filling the free slots (also for tasks that have none,
/// since the network must agree on any finite row), with goals inside or on an obstacle.
fn overlapping(task: &Task, instances: &[ldl_ik::Instance], rng: &mut ChaCha8Rng) -> Vec<Problem> {
    let statics = task
        .problem(Vec2::ZERO, &[])
        .expect("invariant: the task's own obstacles are valid")
        .obstacles;
    let free = MAX_OBSTACLES - statics.len();
    (0..GROUP_ROWS)
        .map(|k| {
            let goal = instances[k].problem.goal;
            let centre = match k % 4 {
                0 => goal,
                1 => Vec2::ZERO,
                2 => 0.5 * goal,
                _ => statics
                    .first()
                    .map_or(Vec2::new(0.5, -0.5), |o| o.circle.center),
            };
            let mut obstacles = statics.clone();
            obstacles.extend((0..free).map(|_| Obstacle {
                circle: Circle {
                    center: centre
                        + Vec2::new(rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1)),
                    radius: rng.random_range(0.2..0.6),
                },
                dynamic: true,
            }));
            let goal = match (k / 4) % 4 {
                0 => goal,
                1 => centre,
                2 => obstacles.first().map_or(centre, |o| o.circle.center),
                _ => obstacles
                    .first()
                    .map_or(goal, |o| o.circle.center + Vec2::new(o.circle.radius, 0.0)),
            };
            Problem { goal, obstacles }
        })
        .collect()
}

/// Runs `solver` (loaded from `file`) on `inputs`: the native (or wasm) outputs.
fn evaluate(file: &ModelFile<'_>, solver: &Solver, inputs: Inputs) -> Result<Case, String> {
    let named = |e: ldl_ik::Error| format!("{}: {e}", file.path);
    let task = solver.task();
    let arm = solver.arm();
    let raw = solver.forward_raw(&inputs.rows).map_err(named)?;
    let selected = solver.forward(&inputs.rows).map_err(named)?;
    let heads = solver.model().meta.architecture.heads;
    let mut margins = Vec::new();
    for (row, hyps) in inputs
        .rows
        .chunks_exact(INPUT_DIM)
        .zip(raw.chunks_exact(heads * DOF))
    {
        let problem = decode(row).map_err(named)?;
        let mut scores: Vec<f32> = hyps
            .chunks_exact(DOF)
            .map(|h| selection_score(task, arm, &[h[0], h[1], h[2]], &problem))
            .collect();
        scores.sort_by(f32::total_cmp);
        margins.push(scores.get(1).map_or(f32::MAX, |second| second - scores[0]));
    }
    let mut kinematics = Vec::new();
    let mut penalties = Vec::new();
    for (theta, row) in inputs
        .angles
        .chunks_exact(DOF)
        .zip(inputs.angle_rows.chunks_exact(INPUT_DIM))
    {
        let theta = [theta[0], theta[1], theta[2]];
        kinematics.extend(arm.joint_positions(&theta).iter().flat_map(|p| [p.x, p.y]));
        let problem = decode(row).map_err(named)?;
        penalties.extend(constraint_values(
            task,
            arm,
            &theta,
            &problem,
            task.joint_slopes,
            task.obstacle_slopes,
        ));
    }
    let header = CaseHeader {
        path: file.path.to_owned(),
        sha256: file.sha256(),
        task: task.id,
        heads: solver.model().meta.architecture.heads,
        constraints: Constraints::of(task).len(),
        groups: inputs.groups,
        angles: inputs.angles.len() / DOF,
    };
    Ok(Case {
        header,
        rows: inputs.rows,
        angles: inputs.angles,
        angle_rows: inputs.angle_rows,
        out: Outputs {
            raw,
            selected,
            margins,
            kinematics,
            penalties,
        },
    })
}

/// The batched, differentiable kinematics and penalties (what training uses) on a case's
/// angle vectors, laid out like [`Outputs::kinematics`] and [`Outputs::penalties`].
pub fn tensor_outputs(case: &Case, solver: &Solver) -> Result<(Vec<f32>, Vec<f32>), String> {
    let run = || -> ldl_ik::Result<(Vec<f32>, Vec<f32>)> {
        let task = solver.task();
        let arm = solver.arm();
        let m = case.header.angles;
        let dev = Device::Cpu;
        let theta = Tensor::from_slice(&case.angles, (m, DOF), &dev)?;
        let (x, y) = arm.joint_positions_tensor(&theta)?;
        let kinematics = Tensor::stack(&[x, y], 2)?.flatten_all()?.to_vec1()?;
        let k = task.obstacle_count();
        let mut goals = Vec::with_capacity(2 * m);
        let mut obstacles = Vec::with_capacity(3 * k * m);
        for row in case.angle_rows.chunks_exact(INPUT_DIM) {
            let p = decode(row)?;
            assert_eq!(p.obstacles.len(), k, "invariant: the task's obstacle count");
            goals.extend([p.goal.x, p.goal.y]);
            obstacles.extend(
                p.obstacles
                    .iter()
                    .flat_map(|o| [o.circle.center.x, o.circle.center.y, o.circle.radius]),
            );
        }
        let goals = Tensor::from_vec(goals, (m, 2), &dev)?;
        let obstacles = Tensor::from_vec(obstacles, (m, k, 3), &dev)?;
        let penalties = constraint_values_tensor(
            task,
            arm,
            &theta,
            &goals,
            &obstacles,
            task.joint_slopes,
            task.obstacle_slopes,
        )?
        .flatten_all()?
        .to_vec1()?;
        Ok((kinematics, penalties))
    };
    run().map_err(|e| format!("{}: {e}", case.header.path))
}

/// The quantities compared, each with its bound (absolute).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Quantity {
    /// Rows, angle vectors and their problems (only differ if regenerated).
    Inputs,
    /// Every head of the network.
    Network,
    /// The chosen hypothesis per row.
    Selected,
    /// Forward kinematics.
    Kinematics,
    /// Constraint values.
    Penalties,
}

impl Quantity {
    /// All, in report order.
    pub const ALL: [Quantity; 5] = [
        Quantity::Inputs,
        Quantity::Network,
        Quantity::Selected,
        Quantity::Kinematics,
        Quantity::Penalties,
    ];

    /// A difference as the bound sees it: absolute, except that network outputs beyond 1
    /// rad are compared relatively (a 24-rad angle for a goal 10 m away has ulps of 2e-6,
    /// so a few ulps of summation order would otherwise pass for an error).
    pub fn measure(self, expected: f32, diff: f32) -> f32 {
        match self {
            Quantity::Network | Quantity::Selected => diff / expected.abs().max(1.0),
            _ => diff,
        }
    }

    /// The largest difference allowed, as [`Quantity::measure`] counts it.
    pub fn tolerance(self) -> f32 {
        match self {
            Quantity::Network | Quantity::Selected => 1e-5,
            Quantity::Inputs | Quantity::Kinematics | Quantity::Penalties => 1e-6,
        }
    }

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Inputs => "inputs",
            Quantity::Network => "network outputs",
            Quantity::Selected => "selected outputs",
            Quantity::Kinematics => "forward kinematics",
            Quantity::Penalties => "penalties",
        }
    }

    /// The quantity a section holds; `None` for the margins, which are not compared.
    fn of_section(section: usize) -> Option<Self> {
        match SECTIONS[section] {
            "rows" | "angles" | "angle_rows" => Some(Quantity::Inputs),
            "raw" => Some(Quantity::Network),
            "selected" => Some(Quantity::Selected),
            "kinematics" => Some(Quantity::Kinematics),
            "penalties" => Some(Quantity::Penalties),
            _ => None,
        }
    }
}

/// The largest difference of one quantity and where it was.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Worst {
    /// Absolute difference (infinite if one side is NaN).
    pub diff: f32,
    /// Where: model, section, entry (and row group), value index.
    pub at: String,
}

/// What comparing two fixtures found.
#[derive(Clone, Debug, Default)]
pub struct Comparison {
    /// Structural differences: models, digests, shapes.
    pub mismatches: Vec<String>,
    /// Largest difference per quantity, over all models.
    pub worst: Vec<(Quantity, Worst)>,
    /// Near-tie rows (see [`TIE_MARGIN`]) where the build chose another head than the fixture,
    /// that head's angles matching the fixture's raw output of it.
    pub ties: usize,
}

impl Comparison {
    /// The largest difference of `q` (0 if none was compared).
    pub fn worst(&self, q: Quantity) -> f32 {
        self.worst
            .iter()
            .find(|(w, _)| *w == q)
            .map_or(0.0, |(_, w)| w.diff)
    }

    /// Everything that fails: mismatches, then every quantity past its bound.
    pub fn failures(&self) -> Vec<String> {
        let mut out = self.mismatches.clone();
        for (q, w) in &self.worst {
            // Never NaN: `values` counts a NaN against a number as an infinite difference.
            if w.diff > q.tolerance() {
                out.push(format!(
                    "{} differ by {:.3e} > {:.0e} at {}",
                    q.name(),
                    w.diff,
                    q.tolerance(),
                    w.at
                ));
            }
        }
        out
    }

    /// One line per quantity: the largest difference and where.
    pub fn summary(&self, label: &str) -> String {
        self.worst
            .iter()
            .map(|(q, w)| {
                let at = if w.diff > 0.0 {
                    format!("at {}", w.at)
                } else {
                    "(every value identical)".to_owned()
                };
                format!(
                    "{label}: max |diff| {:<18} {:.3e} (bound {:.0e}{}) {at}",
                    q.name(),
                    w.diff,
                    q.tolerance(),
                    if matches!(q, Quantity::Network | Quantity::Selected) {
                        ", relative above 1"
                    } else {
                        ""
                    },
                )
            })
            .chain((self.ties > 0).then(|| {
                format!(
                    "{label}: {} near-tie rows chose another head (within {TIE_MARGIN:.0e} of the best score)",
                    self.ties
                )
            }))
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Reports the summary and panics listing the failures, if any.
    pub fn assert_passes(&self, label: &str) {
        report!("{}", self.summary(label));
        let failures = self.failures();
        assert!(
            failures.is_empty(),
            "{label}:\n  {}\nIf a model or the code changed on purpose, regenerate: {REGENERATE}",
            failures.join("\n  ")
        );
    }

    /// Folds one more difference of `q` in.
    pub fn note(&mut self, q: Quantity, diff: f32, at: impl FnOnce() -> String) {
        match self.worst.iter_mut().find(|(w, _)| *w == q) {
            Some((_, w)) if diff <= w.diff => {}
            Some((_, w)) => *w = Worst { diff, at: at() },
            None => self.worst.push((q, Worst { diff, at: at() })),
        }
        self.worst.sort_by_key(|(w, _)| *w);
    }

    /// Compares `actual` against `expected` value by value (`what` names the section, `width`
    /// values per entry) and folds the largest difference in.
    pub fn values(
        &mut self,
        q: Quantity,
        header: &CaseHeader,
        what: &str,
        width: usize,
        expected: &[f32],
        actual: &[f32],
    ) {
        if expected.len() != actual.len() {
            self.mismatches.push(format!(
                "{}: {what} has {} values, expected {}",
                header.path,
                actual.len(),
                expected.len()
            ));
            return;
        }
        let rows_based = matches!(what, "rows" | "raw" | "selected");
        let (mut worst, mut at) = (-1.0f32, 0);
        for (i, (e, a)) in expected.iter().zip(actual).enumerate() {
            let d = if e.is_nan() || a.is_nan() {
                if e.is_nan() && a.is_nan() {
                    0.0
                } else {
                    f32::INFINITY
                }
            } else {
                q.measure(*e, (e - a).abs())
            };
            if d > worst {
                (worst, at) = (d, i);
            }
        }
        if worst < 0.0 {
            return;
        }
        self.note(q, worst, || {
            let entry = at / width;
            let place = if rows_based {
                format!("row {entry} ({})", header.group_of(entry))
            } else {
                format!("angle vector {entry}")
            };
            format!(
                "{} {what} {place} value {}: expected {}, found {}",
                header.path,
                at % width,
                expected[at],
                actual[at]
            )
        });
    }
}

/// Compares a build's fixture (`actual`) with the committed one (`expected`).
pub fn compare(expected: &Golden, actual: &Golden) -> Comparison {
    let mut c = Comparison::default();
    let paths = |g: &Golden| {
        g.cases
            .iter()
            .map(|c| c.header.path.clone())
            .collect::<Vec<_>>()
    };
    if paths(expected) != paths(actual) {
        c.mismatches.push(format!(
            "the fixture was made from models {:?}, the build has {:?}",
            paths(expected),
            paths(actual)
        ));
        return c;
    }
    for (e, a) in expected.cases.iter().zip(&actual.cases) {
        if e.header.sha256 != a.header.sha256 {
            c.mismatches.push(format!(
                "{} changed since the fixture was made: sha256 {}, the fixture has {}",
                a.header.path, a.header.sha256, e.header.sha256
            ));
        }
        let shape = |h: &CaseHeader| (h.task, h.heads, h.constraints, h.groups.clone(), h.angles);
        if shape(&e.header) != shape(&a.header) {
            c.mismatches.push(format!(
                "{}: task, heads, constraints or inputs differ from the fixture's ({:?} vs {:?})",
                a.header.path,
                shape(&a.header),
                shape(&e.header)
            ));
            continue;
        }
        for (i, ((width, _), (ev, av))) in e
            .header
            .layout()
            .into_iter()
            .zip(e.sections().into_iter().zip(a.sections()))
            .enumerate()
        {
            let Some(q) = Quantity::of_section(i) else {
                continue;
            };
            if q == Quantity::Selected {
                let av = &settle_ties(e, &a.out.selected, &mut c.ties);
                c.values(q, &a.header, SECTIONS[i], width, ev, av);
            } else {
                c.values(q, &a.header, SECTIONS[i], width, ev, av);
            }
        }
    }
    c
}

/// `actual` selected angles with every near-tie row where the build chose a different head
/// (within the network bound of the fixture's raw output for that head) replaced by the
/// fixture's choice, counting them in `ties`. Other rows are left to fail.
fn settle_ties(expected: &Case, actual: &[f32], ties: &mut usize) -> Vec<f32> {
    let heads = expected.header.heads;
    let mut out = actual.to_vec();
    if heads == 1 || actual.len() != expected.out.selected.len() {
        return out;
    }
    let tol = Quantity::Network.tolerance();
    for (r, margin) in expected.out.margins.iter().enumerate() {
        let (a, e) = (
            &actual[r * DOF..(r + 1) * DOF],
            &expected.out.selected[r * DOF..(r + 1) * DOF],
        );
        let close = |x: &[f32], y: &[f32]| {
            x.iter()
                .zip(y)
                .all(|(p, q)| Quantity::Network.measure(*q, (p - q).abs()) <= tol)
        };
        if *margin >= TIE_MARGIN || close(a, e) {
            continue;
        }
        let hyps = &expected.out.raw[r * heads * DOF..(r + 1) * heads * DOF];
        if hyps.chunks_exact(DOF).any(|h| close(a, h)) {
            out[r * DOF..(r + 1) * DOF].copy_from_slice(e);
            *ties += 1;
        }
    }
    out
}
