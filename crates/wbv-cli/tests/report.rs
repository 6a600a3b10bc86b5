//! The report page: well-formed, every picture parses, every section there, and it loads in a
//! real browser (headless Chromium, no network).

use std::io::Write;
use std::path::Path;
use std::process::Command;

/// The sections of `wbv run`'s page, in order: the page's structure, kept from drifting.
const RUN_OUTLINE: [(&str, &str); 10] = [
    ("verdict", "Verdict"),
    ("scenario", "Scenario and assumptions"),
    ("schematic", "Model schematic"),
    ("views", "Geometry: side and rear views"),
    ("equations", "Equations of motion"),
    ("modes", "Modes"),
    ("time-histories", "Acceleration against time"),
    ("rms", "r.m.s. and peak accelerations"),
    ("iso2631", "ISO 2631-1 assessment and Directive 2002/44/EC"),
    ("frequency-response", "Frequency responses"),
];

fn run_into(dir: &Path, extra: &[&str]) -> String {
    let mut args = vec!["run", "--duration", "20", "--out", "out"];
    args.extend_from_slice(extra);
    let o = Command::new(env!("CARGO_BIN_EXE_wbv")).args(&args).current_dir(dir).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(stdout.contains("report.html"), "wbv run names the report: {stdout}");
    std::fs::read_to_string(dir.join("out/report.html")).unwrap()
}

#[test]
fn report_is_well_formed_and_has_every_section_in_order() {
    let d = tempfile::tempdir().unwrap();
    let html = run_into(d.path(), &["--png"]);
    let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    let doc = roxmltree::Document::parse_with_options(&html, opts).expect("report.html is well-formed XML");
    let sections: Vec<(String, String)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("section"))
        .map(|n| {
            let h2 = n.children().find(|c| c.has_tag_name("h2")).and_then(|h| h.text()).unwrap_or("").to_string();
            (n.attribute("id").unwrap_or("").to_string(), h2)
        })
        .collect();
    let want: Vec<(String, String)> = RUN_OUTLINE.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
    assert_eq!(sections, want);
    // Self-contained: no scripts, nothing fetched.
    assert!(!html.contains("<script"));
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    // The schematic shows every mass; the table shows Table 2 and its explanation.
    for body in ["head", "viscera", "front_wheel", "rear_wheel"] {
        assert!(html.contains(&format!("{body} ")), "schematic lacks {body}");
    }
    assert!(html.contains("paper Table 2") && html.contains("cannot be reproduced"));
    // The modes by their character and where their energy lies, not by the DOF moving most.
    for s in
        ["character", "most kinetic energy", ">bounce<", ">seat<", "rear wheel hop (rear wheel)", "front wheel hop (front wheel)", "occupant viscera", "front_wheel 99 %"]
    {
        assert!(html.contains(s), "modes section lacks {s:?}");
    }
    assert!(!html.contains("DOF moving most"));
    // The schematic routes the upper–lower torso link around the viscera.
    assert!(html.contains("class=\"detour\""));
    assert!(html.contains("health guidance caution zone"));
    // Every SVG written parses, and PNG copies exist with the PNG signature.
    let out = d.path().join("out");
    let mut svgs = 0;
    for e in std::fs::read_dir(&out).unwrap() {
        let p = e.unwrap().path();
        match p.extension().and_then(|x| x.to_str()) {
            Some("svg") => {
                roxmltree::Document::parse(&std::fs::read_to_string(&p).unwrap()).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                svgs += 1;
            }
            Some("png") => assert_eq!(&std::fs::read(&p).unwrap()[..8], b"\x89PNG\r\n\x1a\n", "{}", p.display()),
            _ => {}
        }
    }
    assert!(svgs >= 16 + 3, "{svgs} SVG files");
    assert!(out.join("caution_zone.svg").exists() && out.join("acceleration_seat.png").exists());
}

/// Chromium's executable, looked up on `PATH` under the names Debian and other distributions give it.
fn chromium() -> Option<std::path::PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).flat_map(|dir| ["chromium", "chromium-browser"].map(|name| dir.join(name))).find(|p| p.is_file())
}

/// Whether the environment makes the browser test mandatory (`.ci/run` sets `WBV_REQUIRE_CHROMIUM=1`
/// after installing Chromium): then a missing browser fails the test instead of skipping it.
fn chromium_required() -> bool {
    std::env::var("WBV_REQUIRE_CHROMIUM").is_ok_and(|v| v == "1")
}

#[test]
fn report_loads_in_headless_chromium() {
    let Some(browser) = chromium() else {
        assert!(!chromium_required(), "WBV_REQUIRE_CHROMIUM=1 but no `chromium` or `chromium-browser` on PATH: `apt-get install chromium` (.ci/run does)");
        // Straight to the process's stderr, not through `eprintln!`, which the test harness
        // captures and hides for a passing test: the skip must show in a plain `cargo test`.
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED: report_loads_in_headless_chromium: chromium not found on PATH (install it, or set WBV_REQUIRE_CHROMIUM=1 to make this a failure)"
        );
        return;
    };
    let d = tempfile::tempdir().unwrap();
    run_into(d.path(), &[]);
    let page = d.path().join("out/report.html");
    let profile = d.path().join("profile");
    let o = Command::new(&browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium starts");
    assert!(o.status.success(), "chromium failed: {}", String::from_utf8_lossy(&o.stderr));
    let dom = String::from_utf8_lossy(&o.stdout);
    for (id, title) in RUN_OUTLINE {
        assert!(dom.contains(&format!("id=\"{id}\"")), "the browser's DOM lacks section {id}");
        assert!(dom.contains(title), "the browser's DOM lacks heading {title}");
    }
    assert!(dom.matches("<svg").count() >= 19, "inline pictures rendered into the DOM");
    let log = String::from_utf8_lossy(&o.stderr);
    for bad in ["Uncaught", "ERR_FILE_NOT_FOUND", "Failed to load resource"] {
        assert!(!log.contains(bad), "browser reported {bad}: {log}");
    }
}

#[test]
fn assess_writes_a_report_with_its_sections() {
    let d = tempfile::tempdir().unwrap();
    // 20 s, 1 kHz, z = 1.0·sin(2π·4t) m/s², x smaller.
    let mut csv = String::from("time,ax,ay,az\n");
    for i in 0..20_000 {
        let t = i as f64 / 1000.0;
        let _ = std::fmt::Write::write_fmt(
            &mut csv,
            format_args!("{t},{},{},{}\n", 0.2 * (2.0 * std::f64::consts::PI * 2.0 * t).sin(), 0.0, (2.0 * std::f64::consts::PI * 4.0 * t).sin()),
        );
    }
    std::fs::write(d.path().join("ride.csv"), csv).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_wbv"))
        .args(["assess", "ride.csv", "--columns", "x=ax,y=ay,z=az", "--hours", "8", "--out", "out"])
        .current_dir(d.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(d.path().join("out/report.html")).unwrap();
    let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    let doc = roxmltree::Document::parse_with_options(&html, opts).expect("well-formed");
    let ids: Vec<&str> = doc.descendants().filter(|n| n.has_tag_name("section")).filter_map(|n| n.attribute("id")).collect();
    assert_eq!(ids, ["verdict", "record", "assessment", "pictures"]);
    assert!(html.contains("caution zone") && html.contains("<svg"));
    assert!(html.contains("Vibration total value a_v"), "the per-axis section lacks a_v");
    // Every warning of the assessment (e.g. the Directive's values reached) is in the report.
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.path().join("out/summary.json")).unwrap()).unwrap();
    for w in summary["warnings"].as_array().expect("warnings in summary.json") {
        let w = w.as_str().unwrap();
        let plain: String = w.chars().take_while(|c| !"<>&\"'".contains(*c)).collect();
        assert!(html.contains(&plain), "report lacks the warning {w:?}");
    }
    roxmltree::Document::parse(&std::fs::read_to_string(d.path().join("out/caution_zone.svg")).unwrap()).unwrap();
}
