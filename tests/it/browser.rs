//! The page at `/` in a real browser: headless Chromium driven over WebDriver
//! (chromedriver, Debian's packages; `.ci/run` installs them) against the real server.
//! Upload generated flat-plate records, train as a job, plot the derivatives, run
//! flutter and check the numbers shown are the API's, trigger a validation error and
//! check its message is shown next to its field; no console errors. Screenshots go to
//! `target/browser/` for people to look at.

use crate::common::fresh_dir;
use crate::common::server::{Server, config, start};
use fantoccini::{Client, ClientBuilder, Locator};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const CHROMIUM: &str = "/usr/bin/chromium";
const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// chromedriver on a free port, killed on drop.
struct Driver {
    child: Child,
    url: String,
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts chromedriver and waits until it answers; a port taken between choosing and
/// binding (another test's listener) is retried with a new one.
fn driver() -> Driver {
    for _ in 0..5 {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let child = Command::new(CHROMEDRIVER)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let mut d = Driver {
            child,
            url: format!("http://127.0.0.1:{port}"),
        };
        let until = Instant::now() + Duration::from_secs(20);
        while Instant::now() < until {
            if d.child.try_wait().unwrap().is_some() {
                break;
            }
            let ok = ureq::get(&format!("{}/status", d.url)).call().is_ok();
            if ok {
                return d;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }
    panic!("chromedriver did not start");
}

/// The browser's console log (chromedriver's legacy log endpoint: W3C WebDriver has
/// none), as (level, message).
#[derive(Debug)]
struct BrowserLog;

impl fantoccini::wd::WebDriverCompatibleCommand for BrowserLog {
    fn endpoint(
        &self,
        base: &url::Url,
        session: Option<&str>,
    ) -> Result<url::Url, url::ParseError> {
        base.join(&format!("session/{}/se/log", session.unwrap_or_default()))
    }
    fn method_and_body(&self, _: &url::Url) -> (http::Method, Option<String>) {
        (http::Method::POST, Some(r#"{"type":"browser"}"#.into()))
    }
}

async fn console(c: &Client) -> Vec<(String, String)> {
    let log = c.issue_cmd(BrowserLog).await.expect("browser log");
    log.as_array()
        .map(|a| {
            a.iter()
                .map(|e| {
                    (
                        e["level"].as_str().unwrap_or("").to_string(),
                        e["message"].to_string(),
                    )
                })
                .collect()
        })
        .unwrap_or_default()
}

async fn text(c: &Client, css: &str) -> String {
    c.find(Locator::Css(css))
        .await
        .unwrap()
        .text()
        .await
        .unwrap()
}

/// Waits until the element exists and its text satisfies `ok` (the page works
/// asynchronously: a status may read "succeeded" before the list shows the model).
async fn wait_text(c: &Client, css: &str, secs: u64, ok: impl Fn(&str) -> bool) -> String {
    let until = Instant::now() + Duration::from_secs(secs);
    loop {
        let t = match c.find(Locator::Css(css)).await {
            Ok(e) => e.text().await.unwrap_or_default(),
            Err(_) => String::new(),
        };
        if ok(&t) {
            return t;
        }
        assert!(Instant::now() < until, "{css}: still {t:?} after {secs} s");
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
}

async fn set(c: &Client, css: &str, value: &str) {
    let e = c.find(Locator::Css(css)).await.unwrap();
    e.clear().await.unwrap();
    e.send_keys(value).await.unwrap();
}

async fn click(c: &Client, css: &str) {
    c.find(Locator::Css(css))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
}

async fn screenshot(c: &Client, name: &str) {
    c.execute("window.scrollTo(0, 0)", vec![]).await.unwrap();
    let png = c.screenshot().await.unwrap();
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/browser");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join(name), png).unwrap();
}

fn installed() -> bool {
    let found = Path::new(CHROMIUM).exists() && Path::new(CHROMEDRIVER).exists();
    if !found {
        assert!(
            std::env::var_os("AEROELM_BROWSER_REQUIRED").is_none(),
            "{CHROMIUM} and {CHROMEDRIVER} must be installed (.ci/run installs them)"
        );
        eprintln!(
            "\n*** SKIPPED the browser test: {CHROMIUM} or {CHROMEDRIVER} missing \
             (apt-get install chromium chromium-driver) ***\n"
        );
    }
    found
}

/// Flat-plate records from the API's own generator, as a file to upload.
fn records(s: &Server, req: &Value, name: &str) -> PathBuf {
    let (st, body) = s.json("POST", "/reference/flat-plate/records", req);
    assert_eq!(st, 200, "{body}");
    let path = crate::common::scratch_path(&format!("{name}.json"));
    std::fs::write(&path, body.to_string()).unwrap();
    path
}

#[test]
fn the_page_trains_plots_and_runs_flutter_in_a_real_browser() {
    if !installed() {
        return;
    }
    let dir = fresh_dir("browser");
    let s = start(&dir, config(None, 16 << 20));
    // Servers start (and stop) outside the WebDriver client's runtime.
    let guarded = start(
        &fresh_dir("browser-token"),
        config(Some("s3cret"), 16 << 20),
    );
    // Small records train in seconds; the default set (2 MB, 48,000 rows per motion)
    // trains for tens of seconds: long enough to be cancelled while it runs.
    let v: Vec<f64> = (0..8).map(|i| 2.0 + 2.0 * f64::from(i)).collect();
    let small = json!({"reduced_velocities": v, "heave_amplitudes": [0.4, 0.8],
        "pitch_amplitudes": [0.0175, 0.035], "points_per_cycle": 40, "cycles": 2});
    let file = records(&s, &small, "browser-small");
    let big = records(&s, &json!({}), "browser-default");
    let d = driver();
    let profile = fresh_dir("browser-profile");
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    rt.block_on(async {
        let mut caps = serde_json::Map::new();
        caps.insert("browserName".into(), json!("chrome"));
        caps.insert("goog:loggingPrefs".into(), json!({"browser": "ALL"}));
        caps.insert(
            "goog:chromeOptions".into(),
            json!({"binary": CHROMIUM, "args": [
                "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--disable-background-networking", "--disable-component-update",
                "--disable-sync", "--no-first-run", "--window-size=1280,2900",
                format!("--user-data-dir={}", profile.display()),
            ]}),
        );
        let connector = hyper_util::client::legacy::connect::HttpConnector::new();
        let c = ClientBuilder::new(connector)
            .capabilities(caps)
            .connect(&d.url)
            .await
            .expect("a WebDriver session");
        cancel(&c, &s, &big).await;
        drive(&c, &s, &file).await;
        with_token(&c, &guarded, &file).await;
        c.close().await.unwrap();
    });
}

async fn drive(c: &Client, s: &Server, file: &Path) {
    c.goto(&format!("{}/", s.base)).await.unwrap();
    assert_eq!(c.title().await.unwrap(), "aeroelm");

    // Train as a job; the progress bar and status follow it to the end.
    set(c, "#train-id", "browser-plate").await;
    let input = c.find(Locator::Css("#train-file")).await.unwrap();
    input.send_keys(&file.display().to_string()).await.unwrap();
    click(c, "#train-start").await;
    wait_text(c, "#train-status", 600, |t| t == "succeeded").await;
    let row = wait_text(c, "#model-rows tr[data-id='browser-plate']", 10, |t| {
        !t.is_empty()
    })
    .await;
    let (_, _, summary) = s.call("GET", "/models/browser-plate", None, &[]);
    let summary: Value = serde_json::from_str(&summary).unwrap();
    let n = summary["components"]["cl_h"]["neurons"].as_u64().unwrap();
    assert!(row.contains(&format!("{n} /")), "row {row:?} vs {summary}");
    // The widest band at each calibrated amplitude, named by its pitch amplitude.
    let ats = summary["bands"]["by_amplitude"].as_array().unwrap();
    assert_eq!(ats.len(), 3, "lowest, reference and highest: {summary}");
    for at in ats {
        let deg = at["pitch_amplitude"].as_f64().unwrap().to_degrees();
        assert!(row.contains(&format!("at {deg:.1} deg")), "row {row:?}");
    }

    // The derivative plot: the API's SVG, loaded as an image.
    click(c, "#deriv-run").await;
    c.wait()
        .at_most(Duration::from_secs(120))
        .for_element(Locator::Css("#deriv-plot img[data-loaded='1']"))
        .await
        .expect("derivative plot shown");

    // Flutter of the reference structure: the numbers shown are the API's.
    click(c, "#fl-run").await;
    c.wait()
        .at_most(Duration::from_secs(120))
        .for_element(Locator::Css("#fl-plot img[data-loaded='1']"))
        .await
        .expect("flutter plot shown");
    let structure = crate::common::structure_json(0.01);
    let body = json!({"structure": structure, "method": "frequency-domain"});
    let (st, api) = s.json("POST", "/models/browser-plate/flutter", &body);
    assert_eq!(st, 200, "{api}");
    let u = api["critical_wind_speed"]
        .as_f64()
        .expect("flutter in range");
    assert_eq!(text(c, "#fl-ucr").await, format!("{u:.2}"));
    let f = api["flutter_frequency"].as_f64().unwrap();
    assert_eq!(text(c, "#fl-f").await, format!("{f:.4}"));
    let d = api["divergence_wind_speed"]
        .as_f64()
        .expect("a plate diverges");
    assert_eq!(text(c, "#fl-div").await, format!("{d:.2}"));
    for (field, id) in [
        ("critical_wind_speed_interval", "#fl-ucr-iv"),
        ("divergence_wind_speed_interval", "#fl-div-iv"),
    ] {
        let shown = match api[field].as_array() {
            Some(iv) => format!(
                "[{:.2}, {:.2}]",
                iv[0].as_f64().unwrap(),
                iv[1].as_f64().unwrap()
            ),
            None => "none".to_string(),
        };
        assert_eq!(text(c, id).await, shown, "{field}");
    }
    // With a static moment slope the divergence shown is the API's from it, without an
    // interval.
    set(c, "#fl-cm", "1.5").await;
    click(c, "#fl-run").await;
    let mut sloped = body.clone();
    sloped["static_slopes"] = json!({"moment": 1.5});
    let (st, api) = s.json("POST", "/models/browser-plate/flutter", &sloped);
    assert_eq!(st, 200, "{api}");
    let d = api["divergence_wind_speed"].as_f64().expect("it diverges");
    let want = format!("{d:.2}");
    let shown = wait_text(c, "#fl-div", 120, |t| t == want).await;
    assert_eq!(shown, want);
    assert_eq!(text(c, "#fl-div-iv").await, "none");
    set(c, "#fl-cm", "").await;
    // A response history: the growth rate shown is the API's.
    click(c, "#re-run").await;
    c.wait()
        .at_most(Duration::from_secs(120))
        .for_element(Locator::Css("#re-plot img[data-loaded='1']"))
        .await
        .expect("response plot shown");
    let rbody = json!({"structure": structure, "wind_speed": 70.0, "duration": 120.0,
        "initial": {"heave": 0.0, "pitch": 0.02}, "every": 5});
    let (st, r) = s.json("POST", "/models/browser-plate/response", &rbody);
    assert_eq!(st, 200, "{r}");
    let g = r["growth_rate"].as_f64().unwrap();
    assert_eq!(text(c, "#re-growth").await, format!("{g:.3e}"));

    // Forces under a harmonic motion.
    click(c, "#fo-run").await;
    c.wait()
        .at_most(Duration::from_secs(60))
        .for_element(Locator::Css("#fo-plot img[data-loaded='1']"))
        .await
        .expect("force plot shown");
    screenshot(c, "page.png").await;
    let errors: Vec<_> = console(c)
        .await
        .into_iter()
        .filter(|(level, _)| level == "SEVERE")
        .collect();
    assert!(errors.is_empty(), "console errors: {errors:?}");

    // A validation error: the problem's title and detail beside the faulty field.
    set(c, "#fl-mass", "-1").await;
    click(c, "#fl-run").await;
    let shown = wait_text(c, "[data-for='/structure/mass']", 60, |t| !t.is_empty()).await;
    let mut bad = body.clone();
    bad["structure"]["mass"] = json!(-1.0);
    let (st, problem) = s.json("POST", "/models/browser-plate/flutter", &bad);
    assert_eq!(st, 422);
    let expected = format!(
        "{}: {}",
        problem["title"].as_str().unwrap(),
        problem["errors"][0]["detail"].as_str().unwrap()
    );
    assert_eq!(shown, expected);
    screenshot(c, "page-validation-error.png").await;
    // The only console entry now is the browser's own report of the 422 it was shown.
    for (level, message) in console(c).await {
        assert!(
            level != "SEVERE" || message.contains("422"),
            "console error: {message}"
        );
    }
}

/// A server with a token: the page asks for it on the 401 and sends it once typed.
async fn with_token(c: &Client, s: &Server, file: &Path) {
    c.goto(&format!("{}/", s.base)).await.unwrap();
    set(c, "#train-id", "guarded").await;
    let input = c.find(Locator::Css("#train-file")).await.unwrap();
    input.send_keys(&file.display().to_string()).await.unwrap();
    click(c, "#train-start").await;
    let asked = wait_text(c, "#token-err", 30, |t| !t.is_empty()).await;
    assert!(asked.starts_with("Unauthorized"), "{asked}");
    set(c, "#token", "s3cret").await;
    click(c, "#train-start").await;
    wait_text(c, "#train-status", 600, |t| t == "succeeded").await;
    assert!(text(c, "#token-err").await.is_empty());
    wait_text(c, "#model-rows tr[data-id='guarded']", 10, |t| {
        !t.is_empty()
    })
    .await;
}

/// A long training cancelled from the page: the job ends `cancelled`, no model appears.
async fn cancel(c: &Client, s: &Server, file: &Path) {
    c.goto(&format!("{}/", s.base)).await.unwrap();
    set(c, "#train-id", "cancelled-one").await;
    let input = c.find(Locator::Css("#train-file")).await.unwrap();
    input.send_keys(&file.display().to_string()).await.unwrap();
    click(c, "#train-start").await;
    wait_text(c, "#train-status", 60, |t| t == "running").await;
    click(c, "#train-cancel").await;
    wait_text(c, "#train-status", 120, |t| t == "cancelled").await;
    let (st, _, _) = s.call("GET", "/models/cancelled-one", None, &[]);
    assert_eq!(st, 404, "a cancelled training stores nothing");
}
