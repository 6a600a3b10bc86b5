//! `wbv exposure --op AW:DURATION… [--vdv VDV:MEASURED:EXPOSURE…] [--json]`: a working day
//! of several operations combined into A(8) (and the daily VDV), against Directive 2002/44/EC.

use crate::output::print_json;
use crate::table::Table;
use anyhow::{bail, Context, Result};
use clap::Args;
use serde::Serialize;
use wbv_iso2631::exposure::{self, format_hours, Operation, VdvOperation};

/// Combine the operations of a working day into the daily exposure A(8) = √(Σ a_i² T_i / 8 h)
/// and compare it with the Directive 2002/44/EC action value (0.5 m/s²) and limit value
/// (1.15 m/s²).
///
/// An operation is `AW:DURATION`: AW is the level compared with the Directive, m/s² — the
/// governing axis's k·a_w (1.4·a_wx or 1.4·a_wy horizontally, a_wz vertically); DURATION is a
/// number with a unit, h, min or s, or a sum of such terms: `3h`, `2.5h`, `90min`, `3600s`,
/// `1h30min`. The VDV route takes `VDV:MEASURED:EXPOSURE`: a VDV (m/s^1.75) measured over
/// MEASURED and the daily EXPOSURE at that condition, e.g. `12.5:30min:4h`.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("operations").required(true).multiple(true).args(["ops", "vdv", "summaries"])))]
#[command(
    after_help = "Examples:\n  wbv exposure --op 0.8:3h --op 0.4:2.5h\n  wbv exposure --op 1.1:90min --op 0.3:5h --json\n  wbv exposure --op 0.6:4h --vdv 12.5:30min:4h\n  wbv exposure --summary ploughing/summary.json:5h --summary transport/summary.json:2h"
)]
pub struct ExposureArgs {
    /// An operation AW:DURATION (m/s², with h, min or s), e.g. 0.8:3h; repeatable.
    #[arg(long = "op", value_name = "AW:DURATION", allow_hyphen_values = true, value_parser = parse_op)]
    pub ops: Vec<Operation>,
    /// A measured condition: the summary.json of `wbv assess --out` (or its `--json` output) and
    /// the hours a day spent in it, FILE:DURATION; repeatable. Combined axis by axis with their
    /// k factors, then judged as one day.
    #[arg(long = "summary", value_name = "FILE:DURATION", conflicts_with_all = ["ops", "vdv"], value_parser = parse_summary_arg)]
    pub summaries: Vec<(String, f64)>,
    /// A VDV operation VDV:MEASURED:EXPOSURE (m/s^1.75; durations as for --op), e.g. 12.5:30min:4h; repeatable.
    #[arg(long = "vdv", value_name = "VDV:MEASURED:EXPOSURE", allow_hyphen_values = true, value_parser = parse_vdv)]
    pub vdv: Vec<VdvOperation>,
    /// Print one JSON object on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// One operation and its share of the day.
#[derive(Serialize)]
pub struct OperationSummary {
    /// Level (k·a_w), m/s².
    pub aw: f64,
    pub duration_s: f64,
    pub duration_h: f64,
    /// Partial exposure A_i(8) = a_i·√(T_i/8 h), m/s².
    pub partial_a8: f64,
    /// Share of the day's vibration energy Σa²T, %.
    pub share_percent: f64,
}

/// One VDV operation scaled to its daily duration.
#[derive(Serialize)]
pub struct VdvOperationSummary {
    pub vdv: f64,
    pub measured_s: f64,
    pub exposure_s: f64,
    /// VDV·(T_exp/T_meas)^¼, m/s^1.75.
    pub vdv_exposure: f64,
}

/// The VDV route.
#[derive(Serialize)]
pub struct VdvSummary {
    pub operations: Vec<VdvOperationSummary>,
    /// (Σ VDV_i⁴ T_exp,i/T_meas,i)^¼, m/s^1.75.
    pub vdv_day: f64,
    pub total_exposure_s: f64,
    pub action_value: f64,
    pub limit_value: f64,
    pub exceeds_action_value: bool,
    pub exceeds_limit_value: bool,
    /// Hours a day, at the combined daily level, for the daily VDV to reach 9.1 m/s^1.75.
    pub hours_to_action_value: f64,
    /// The same for 21 m/s^1.75.
    pub hours_to_limit_value: f64,
}

/// Everything `wbv exposure` reports (null fields: no --op given).
#[derive(Serialize)]
pub struct Summary {
    pub operations: Vec<OperationSummary>,
    pub total_duration_s: f64,
    pub total_duration_h: f64,
    /// A(8), m/s².
    pub a8: Option<f64>,
    /// The level that, held for the total duration, gives the same A(8): √(Σa²T/ΣT), m/s².
    pub equivalent_aw: Option<f64>,
    pub action_value: f64,
    pub limit_value: f64,
    pub exceeds_action_value: Option<bool>,
    pub exceeds_limit_value: Option<bool>,
    /// Hours a day at the combined level (same mix of operations) for A(8) to reach 0.5 m/s².
    pub hours_to_action_value: Option<f64>,
    /// The same for 1.15 m/s².
    pub hours_to_limit_value: Option<f64>,
    pub vdv: Option<VdvSummary>,
    pub verdict: String,
}

/// Parses a duration: a number with a unit (h, min, s), or a sum of such terms ("1h30min").
/// Returns seconds.
pub fn parse_duration(text: &str) -> Result<f64> {
    let s = text.trim();
    let hint = "a number with a unit h, min or s, e.g. 3h, 2.5h, 90min, 3600s, 1h30min";
    if s.is_empty() {
        bail!("empty duration; expected {hint}");
    }
    if s.starts_with('-') {
        bail!("duration '{s}' is negative; durations must not be negative");
    }
    let mut total = 0.0;
    let mut rest = s;
    while !rest.is_empty() {
        let n_end = rest.find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '+')).unwrap_or(rest.len());
        let (n, tail) = rest.split_at(n_end);
        let tail = tail.trim_start();
        let u_end = tail.find(|c: char| !c.is_ascii_alphabetic()).unwrap_or(tail.len());
        let (u, tail) = tail.split_at(u_end);
        if n.is_empty() {
            bail!("duration '{s}': expected {hint}");
        }
        let v: f64 = n.parse().map_err(|_| anyhow::anyhow!("duration '{s}': '{n}' is not a number; expected {hint}"))?;
        let factor = match u.to_ascii_lowercase().as_str() {
            "h" | "hr" | "hrs" | "hour" | "hours" => 3600.0,
            "min" | "mins" | "minute" | "minutes" => 60.0,
            "s" | "sec" | "secs" | "second" | "seconds" => 1.0,
            "" => bail!("duration '{s}': '{n}' has no unit; expected {hint}"),
            "m" => bail!("duration '{s}': 'm' is ambiguous; write min for minutes"),
            other => bail!("duration '{s}': unknown unit '{other}'; expected {hint}"),
        };
        total += v * factor;
        rest = tail.trim_start();
    }
    if !total.is_finite() {
        bail!("duration '{s}' is not finite");
    }
    Ok(total)
}

fn parse_level(text: &str, what: &str) -> Result<f64> {
    let t = text.trim();
    let v: f64 = t.parse().map_err(|_| anyhow::anyhow!("{what} '{t}' is not a number"))?;
    if !v.is_finite() {
        bail!("{what} '{t}' is not finite");
    }
    if v < 0.0 {
        bail!("{what} '{t}' is negative");
    }
    Ok(v)
}

/// `AW:DURATION` → operation: the argument parser's reading of `--op`, so that a malformed one
/// is a usage error (exit 2). Its message follows clap's "invalid value '…' for '--op'".
fn parse_op(text: &str) -> std::result::Result<Operation, String> {
    let read = || -> Result<Operation> {
        let Some((a, d)) = text.split_once(':') else {
            bail!("no ':' between level and duration");
        };
        Ok(Operation::new(parse_level(a, "level")?, parse_duration(d)?)?)
    };
    read().map_err(|e| format!("{e:#} (expected AW:DURATION, e.g. 0.8:3h; a_w in m/s², duration in h, min or s)"))
}

/// `VDV:MEASURED:EXPOSURE` → VDV operation, read by the argument parser as [`parse_op`].
fn parse_vdv(text: &str) -> std::result::Result<VdvOperation, String> {
    let read = || -> Result<VdvOperation> {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            bail!("{} field(s) where 3 are needed", parts.len());
        }
        let (vdv, measured_s, exposure_s) = (parse_level(parts[0], "VDV")?, parse_duration(parts[1])?, parse_duration(parts[2])?);
        if measured_s <= 0.0 {
            bail!("the measurement duration must be more than 0");
        }
        Ok(VdvOperation { vdv, measured_s, exposure_s })
    };
    read().map_err(|e| format!("{e:#} (expected VDV:MEASURED:EXPOSURE, e.g. 12.5:30min:4h; VDV in m/s^1.75)"))
}

/// `FILE:DURATION` of `--summary`, its form checked by the argument parser as [`parse_op`] (the
/// file is read later): the file and the daily duration, s.
fn parse_summary_arg(text: &str) -> std::result::Result<(String, f64), String> {
    let expected = "(expected FILE:DURATION, e.g. ride/summary.json:5h)";
    let Some((file, d)) = text.rsplit_once(':') else {
        return Err(format!("no ':' between the file and the hours a day {expected}"));
    };
    let duration_s = parse_duration(d).map_err(|e| format!("{e:#} {expected}"))?;
    Ok((file.to_string(), duration_s))
}

/// "after 3 h 10 min" / "never" / "not within a 24 h day".
fn after(h: f64) -> String {
    if !(h.is_finite() && h >= 0.0) {
        "never".into()
    } else if h > 24.0 {
        "not within a 24 h day".into()
    } else {
        format!("after {}", format_hours(h))
    }
}

/// Combines the operations.
pub fn combine(args: &ExposureArgs) -> Result<Summary> {
    let (ops, vops) = (&args.ops, &args.vdv);
    let total_s: f64 = ops.iter().map(|o| o.duration_s).sum();
    if total_s > 24.0 * 3600.0 {
        bail!("--op: the operations add up to {:.2} h, more than a 24 h day", total_s / 3600.0);
    }
    let energy: f64 = ops.iter().map(|o| o.aw * o.aw * o.duration_s).sum();
    let operations = ops
        .iter()
        .map(|o| OperationSummary {
            aw: o.aw,
            duration_s: o.duration_s,
            duration_h: o.duration_s / 3600.0,
            partial_a8: exposure::a8(&[*o]),
            share_percent: if energy > 0.0 { 100.0 * o.aw * o.aw * o.duration_s / energy } else { 0.0 },
        })
        .collect();
    let mut verdict = String::new();
    let (a8, equivalent_aw, hta, htl) = if ops.is_empty() {
        (None, None, None, None)
    } else {
        let a8 = exposure::a8_checked(ops)?;
        let eq = if total_s > 0.0 { (energy / total_s).sqrt() } else { 0.0 };
        let hta = exposure::hours_to_reach_a8(eq, exposure::ACTION_A8);
        let htl = exposure::hours_to_reach_a8(eq, exposure::LIMIT_A8);
        let state = if a8 > exposure::LIMIT_A8 {
            "above the limit value: exposure must be reduced at once"
        } else if a8 > exposure::ACTION_A8 {
            "above the action value: a programme to reduce exposure is required"
        } else {
            "below the action value"
        };
        verdict += &format!("A(8) = {a8:.2} m/s² over {}, {state}. ", format_hours(total_s / 3600.0));
        verdict += &format!(
            "At the combined daily level (equivalent a_w = {eq:.2} m/s²) the action value is {} and the limit value {}.",
            match after(hta).as_str() {
                "never" => "never reached".to_string(),
                a if a.starts_with("not") => a.to_string(),
                a => format!("reached {a}"),
            },
            after(htl)
        );
        (Some(a8), Some(eq), Some(hta), Some(htl))
    };
    let vdv = if vops.is_empty() {
        None
    } else {
        let total_exp: f64 = vops.iter().map(|o| o.exposure_s).sum();
        if total_exp > 24.0 * 3600.0 {
            bail!("--vdv: the exposures add up to {:.2} h, more than a 24 h day", total_exp / 3600.0);
        }
        let day = exposure::vdv_day(vops)?;
        let operations = vops
            .iter()
            .map(|o| Ok(VdvOperationSummary { vdv: o.vdv, measured_s: o.measured_s, exposure_s: o.exposure_s, vdv_exposure: exposure::vdv_day(&[*o])? }))
            .collect::<Result<Vec<_>>>()?;
        let reach = |th: f64| if total_exp > 0.0 { exposure::hours_to_reach_vdv(day, total_exp, th) } else { f64::INFINITY };
        let s = VdvSummary {
            operations,
            vdv_day: day,
            total_exposure_s: total_exp,
            action_value: exposure::ACTION_VDV,
            limit_value: exposure::LIMIT_VDV,
            exceeds_action_value: day > exposure::ACTION_VDV,
            exceeds_limit_value: day > exposure::LIMIT_VDV,
            hours_to_action_value: reach(exposure::ACTION_VDV),
            hours_to_limit_value: reach(exposure::LIMIT_VDV),
        };
        let state = if s.exceeds_limit_value {
            "above the limit value"
        } else if s.exceeds_action_value {
            "above the action value"
        } else {
            "below the action value"
        };
        if !verdict.is_empty() {
            verdict.push(' ');
        }
        verdict += &format!(
            "By VDV: {day:.1} m/s^1.75 over {}, {state}; at that mix the action value is {} and the limit value {}.",
            format_hours(total_exp / 3600.0),
            match after(s.hours_to_action_value).as_str() {
                "never" => "never reached".to_string(),
                a if a.starts_with("not") => a.to_string(),
                a => format!("reached {a}"),
            },
            after(s.hours_to_limit_value)
        );
        Some(s)
    };
    Ok(Summary {
        operations,
        total_duration_s: total_s,
        total_duration_h: total_s / 3600.0,
        a8,
        equivalent_aw,
        action_value: exposure::ACTION_A8,
        limit_value: exposure::LIMIT_A8,
        exceeds_action_value: a8.map(|a| a > exposure::ACTION_A8),
        exceeds_limit_value: a8.map(|a| a > exposure::LIMIT_A8),
        hours_to_action_value: hta,
        hours_to_limit_value: htl,
        vdv,
        verdict: verdict.trim().to_string(),
    })
}

fn hours_text(h: f64) -> String {
    if h.is_finite() {
        format_hours(h)
    } else {
        "never".into()
    }
}

/// Prints the tables for people.
pub fn print_human(s: &Summary) {
    if let Some(a8) = s.a8 {
        let mut t = Table::new(["operation", "a_w (m/s²)", "duration", "partial A(8) (m/s²)", "share of dose (%)"]);
        for (i, o) in s.operations.iter().enumerate() {
            t.row([format!("{}", i + 1), format!("{:.3}", o.aw), format_hours(o.duration_h), format!("{:.3}", o.partial_a8), format!("{:.1}", o.share_percent)]);
        }
        t.row(["day".to_string(), format!("{:.3}", s.equivalent_aw.unwrap_or(0.0)), format_hours(s.total_duration_h), format!("{a8:.3}"), "100.0".into()]);
        print!("{}", t.render());
        println!();
        println!("A(8) = {a8:.3} m/s² (Directive 2002/44/EC: A(8) = √(Σ a_i² T_i / 8 h))");
        println!(
            "  action value {} m/s²: {};  limit value {} m/s²: {}",
            s.action_value,
            if s.exceeds_action_value == Some(true) { "exceeded" } else { "not exceeded" },
            s.limit_value,
            if s.exceeds_limit_value == Some(true) { "exceeded" } else { "not exceeded" }
        );
        println!(
            "  at the combined level {:.3} m/s²: action value after {}, limit value after {}",
            s.equivalent_aw.unwrap_or(0.0),
            hours_text(s.hours_to_action_value.unwrap_or(f64::INFINITY)),
            hours_text(s.hours_to_limit_value.unwrap_or(f64::INFINITY))
        );
    }
    if let Some(v) = &s.vdv {
        if s.a8.is_some() {
            println!();
        }
        let mut t = Table::new(["VDV operation", "VDV (m/s^1.75)", "measured", "daily exposure", "VDV over exposure (m/s^1.75)"]);
        for (i, o) in v.operations.iter().enumerate() {
            t.row([
                format!("{}", i + 1),
                format!("{:.2}", o.vdv),
                format_hours(o.measured_s / 3600.0),
                format_hours(o.exposure_s / 3600.0),
                format!("{:.2}", o.vdv_exposure),
            ]);
        }
        print!("{}", t.render());
        println!();
        println!("VDV(day) = {:.2} m/s^1.75 ((Σ VDV_i⁴ T_exp,i / T_meas,i)^¼)", v.vdv_day);
        println!(
            "  action value {} m/s^1.75: {} (after {});  limit value {} m/s^1.75: {} (after {})",
            v.action_value,
            if v.exceeds_action_value { "exceeded" } else { "not exceeded" },
            hours_text(v.hours_to_action_value),
            v.limit_value,
            if v.exceeds_limit_value { "exceeded" } else { "not exceeded" },
            hours_text(v.hours_to_limit_value)
        );
    }
    println!();
    println!("Verdict: {}", s.verdict);
}

/// The fields of an assessment summary that a day needs.
#[derive(serde::Deserialize)]
struct SummaryFile {
    duration_s: f64,
    position: String,
    purpose: String,
    axes: Vec<SummaryAxis>,
}

#[derive(serde::Deserialize)]
struct SummaryAxis {
    axis: wbv_iso2631::Axis,
    weighting: String,
    k: f64,
    aw: f64,
    vdv: f64,
}

/// One condition of the day: the summary `file` and its daily `duration_s`, s.
fn read_summary(file: &str, duration_s: f64) -> Result<(wbv_iso2631::assessment::DayPart, String, String)> {
    let body = std::fs::read_to_string(file).with_context(|| format!("--summary: cannot read {file}"))?;
    let s: SummaryFile = serde_json::from_str(&body).with_context(|| format!("{file}: not the summary of `wbv assess` (summary.json or its --json output)"))?;
    let mut axes = Vec::new();
    for a in s.axes {
        let weighting: wbv_iso2631::Weighting = a.weighting.parse().with_context(|| format!("{file}: axis {}", a.axis))?;
        axes.push(wbv_iso2631::assessment::PartAxis { axis: a.axis, weighting, k: a.k, aw: a.aw, vdv: a.vdv });
    }
    Ok((wbv_iso2631::assessment::DayPart { source: file.to_string(), measured_s: s.duration_s, hours: duration_s / 3600.0, axes }, s.position, s.purpose))
}

/// The day of several measured conditions, judged once.
pub fn combine_summaries(args: &ExposureArgs) -> Result<wbv_iso2631::Assessment> {
    let mut parts = Vec::new();
    let mut place: Option<(String, String)> = None;
    for (file, duration_s) in &args.summaries {
        let (part, position, purpose) = read_summary(file, *duration_s)?;
        match &place {
            Some((p, q)) if *p != position || *q != purpose => {
                bail!(
                    "--summary {}: assessed for {purpose} at the {position}, another condition for {q} at the {p}; a day is judged at one position for one purpose",
                    part.source
                )
            }
            _ => place = Some((position, purpose)),
        }
        parts.push(part);
    }
    let (position, purpose) = place.context("--summary: no condition given")?;
    let setup = wbv_iso2631::Setup { position: position.parse()?, purpose: purpose.parse()?, ..wbv_iso2631::Setup::seat_health(None) };
    Ok(wbv_iso2631::assessment::combine_day(setup, &parts)?)
}

/// Runs `wbv exposure`.
pub fn run(args: &ExposureArgs) -> Result<()> {
    if !args.summaries.is_empty() {
        let a = combine_summaries(args)?;
        if args.json {
            print_json(&a)?;
        } else {
            print!("{}", crate::render::assessment::assessment_text(&a, "Working day"));
        }
        return Ok(());
    }
    let s = combine(args)?;
    if args.json {
        print_json(&s)?;
    } else {
        print_human(&s);
    }
    Ok(())
}
