//! SVG training plots from a metrics log: loss, multipliers, violation rates over the iterations.

use std::path::Path;

use anyhow::{Context, Result};
use ldl_ik::TaskId;
use plotters::prelude::*;

use crate::train::files::write_atomic;
use crate::train::log::{read_log, Record};

const W: u32 = 900;
const H: u32 = 900;

fn series_color(i: usize) -> RGBColor {
    let p = Palette99::pick(i).to_rgba();
    RGBColor(p.0, p.1, p.2)
}

/// The name of constraint `j` of `task` (multiplier order).
pub fn constraint_name(task: TaskId, j: usize) -> String {
    let t = task.task();
    let joints = if t.limits_enforced { 3 } else { 0 };
    const POINTS: [&str; 3] = ["p1", "p2", "ee"];
    match j {
        0 => "position".to_owned(),
        j if j <= joints => format!("θ{} limit", j - 1),
        j => {
            let k = j - 1 - joints;
            format!("obst{} {}", k / 3 + 1, POINTS[k % 3])
        }
    }
}

/// Draws the three panels of `log` into `out` (written atomically).
pub fn training_plot(log: &Path, out: &Path, task: TaskId) -> Result<()> {
    let records = read_log(log)?;
    let svg = render(&records, task)?;
    write_atomic(out, svg.as_bytes())
}

fn render(records: &[Record], task: TaskId) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (W, H)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        let panels = root.split_evenly((3, 1));
        let x_max = records.last().map_or(1, |r| r.iteration).max(1) as f64;
        let xs: Vec<f64> = records.iter().map(|r| r.iteration as f64).collect();

        let loss: Vec<f64> = records.iter().map(|r| r.loss.abs().max(1e-12)).collect();
        let err: Vec<f64> = records.iter().map(|r| r.err_cm_mean.max(1e-6)).collect();
        panel_log(
            &panels[0],
            &format!("{task}: training loss and validation mean error"),
            x_max,
            &[
                ("|loss| (mean over the iteration)", &loss),
                ("validation error (cm)", &err),
            ],
            &xs,
        )?;

        let c = records.first().map_or(0, |r| r.multipliers.len());
        let lambdas: Vec<(String, Vec<f64>)> = (0..c)
            .map(|j| {
                (
                    format!("λ {}", constraint_name(task, j)),
                    records.iter().map(|r| r.multipliers[j] as f64).collect(),
                )
            })
            .collect();
        panel_linear(&panels[1], "multipliers", x_max, &lambdas, &xs)?;

        // The position "violation" (error > 1 cm) is the error panel's story; keep the rates readable.
        let rates: Vec<(String, Vec<f64>)> = (1..c)
            .map(|j| {
                (
                    constraint_name(task, j),
                    records.iter().map(|r| r.violation_pct[j]).collect(),
                )
            })
            .collect();
        panel_linear(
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

fn panel_log(
    area: &Area,
    title: &str,
    x_max: f64,
    series: &[(&str, &Vec<f64>)],
    xs: &[f64],
) -> Result<()> {
    let all = series.iter().flat_map(|(_, v)| v.iter().copied());
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (lo, hi) = if lo.is_finite() {
        (lo * 0.8, hi * 1.25)
    } else {
        (1e-3, 1.0)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..x_max, (lo..hi).log_scale())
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
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))
        .context("drawing the legend")
}

fn panel_linear(
    area: &Area,
    title: &str,
    x_max: f64,
    series: &[(String, Vec<f64>)],
    xs: &[f64],
) -> Result<()> {
    let hi = series
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .fold(0f64, f64::max)
        .max(1e-3)
        * 1.1;
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..x_max, 0f64..hi)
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
