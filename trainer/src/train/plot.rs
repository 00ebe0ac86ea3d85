//! SVG training plots from a metrics log: loss, multipliers, violation rates over the iterations.

use std::path::Path;

use anyhow::{Context, Result};
use ldl_ik::{Constraints, TaskId};
use plotters::prelude::*;

use super::log::{read_log, Record};
use crate::atomic::write_atomic;

const W: u32 = 900;
const H: u32 = 900;

fn series_color(i: usize) -> RGBColor {
    let p = Palette99::pick(i).to_rgba();
    RGBColor(p.0, p.1, p.2)
}

/// Draws the three panels of `log` into `out` (written atomically).
pub fn training_plot(log: &Path, out: &Path, task: TaskId) -> Result<()> {
    let records = read_log(log)?;
    let svg = render(&records, task)?;
    write_atomic(out, svg.as_bytes())
}

fn render(records: &[Record], task: TaskId) -> Result<String> {
    let names = Constraints::of(&task.task()).names();
    for r in records {
        anyhow::ensure!(
            r.multipliers.len() == names.len() && r.validation.violation_pct.len() == names.len(),
            "iteration {}: {} multipliers and {} violation rates, task {task} has {} constraints",
            r.iteration,
            r.multipliers.len(),
            r.validation.violation_pct.len(),
            names.len()
        );
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (W, H)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        let panels = root.split_evenly((3, 1));
        let x_max = records.last().map_or(1, |r| r.iteration).max(1) as f64;
        let xs: Vec<f64> = records.iter().map(|r| r.iteration as f64).collect();

        // Loss and error span decades: plotted as log10.
        let log10 = |v: f64| v.abs().max(1e-12).log10();
        let curves: Vec<(String, Vec<f64>)> = vec![
            (
                "log10 |loss| (mean over the iteration)".to_owned(),
                records.iter().map(|r| log10(r.loss)).collect(),
            ),
            (
                "log10 validation mean error (cm)".to_owned(),
                records
                    .iter()
                    .map(|r| log10(r.validation.pos_err_cm_mean))
                    .collect(),
            ),
        ];
        panel(
            &panels[0],
            &format!("{task}: training loss and validation mean error (log10)"),
            x_max,
            &curves,
            &xs,
        )?;

        let c = names.len();
        let lambdas: Vec<(String, Vec<f64>)> = (0..c)
            .map(|j| {
                (
                    format!("λ {}", names[j]),
                    records.iter().map(|r| r.multipliers[j] as f64).collect(),
                )
            })
            .collect();
        panel(&panels[1], "multipliers", x_max, &lambdas, &xs)?;

        // The position "violation" (error > 1 cm) is the error panel's story; keep the rates readable.
        let rates: Vec<(String, Vec<f64>)> = (1..c)
            .map(|j| {
                (
                    names[j].clone(),
                    records
                        .iter()
                        .map(|r| r.validation.violation_pct[j])
                        .collect(),
                )
            })
            .collect();
        panel(
            &panels[2],
            "validation violation rate (%)",
            x_max,
            &rates,
            &xs,
        )?;
        root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    Ok(svg)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn panel(
    area: &Area,
    title: &str,
    x_max: f64,
    series: &[(String, Vec<f64>)],
    xs: &[f64],
) -> Result<()> {
    let (lo, hi) = series
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .fold((0f64, 1e-3f64), |(a, b), v| (a.min(v), b.max(v)));
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (if lo < 0.0 { lo - pad } else { 0.0 }, hi + pad);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..x_max, lo..hi)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc("iteration")
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    for (i, (name, v)) in series.iter().enumerate() {
        let color = series_color(i);
        chart
            .draw_series(LineSeries::new(
                xs.iter().copied().zip(v.iter().copied()),
                color,
            ))
            .map_err(|e| anyhow::anyhow!("{e}"))?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))
        .context("drawing the legend")
}

/// `trainer plot`: redraws a run's SVG from its metrics log.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The task the log is for.
    #[arg(long)]
    pub task: TaskId,
    /// The metrics log (JSON lines) written by `trainer train`.
    #[arg(long)]
    pub log: std::path::PathBuf,
    /// The SVG to write.
    #[arg(long)]
    pub out: std::path::PathBuf,
}

pub fn run(args: &Args) -> Result<()> {
    training_plot(&args.log, &args.out, args.task)
        .with_context(|| format!("plotting {}", args.log.display()))
}
