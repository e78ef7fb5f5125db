//! The study's per-(case, ensemble size) scores and their summary over cases.

use aeroelm::aero::study;

/// One (case, ensemble size)'s scores; flutter entries per structure.
#[derive(Default, Clone)]
pub struct Scores {
    /// TF error [median, max].
    pub tf: [f64; 2],
    /// TF error [median, max] with the derivatives at the smallest and at the largest
    /// trained amplitudes (the default is the reference amplitude): how amplitude-dependent the fit is.
    pub tf_at_extremes: [[f64; 2]; 2],
    /// Fraction of (v_r, derivative) points whose oracle is inside the band.
    pub coverage: f64,
    /// Median band half-width over median absolute error.
    pub width_ratio: f64,
    /// Points outside the band and all points, in the inner 80 % of the trained range
    /// and in its outer 20 % ([`study::range_position`] below and above 0.8).
    pub outside: [[usize; 2]; 2],
    /// FD relative errors [U, f].
    pub fd: Vec<[f64; 2]>,
    /// FD: oracle U inside the interval; interval half-width relative to U.
    pub fd_interval: Vec<(bool, f64)>,
    /// U_div relative error against the oracle's reading at the same reduced velocity.
    pub divergence: Vec<f64>,
    /// U_div: oracle reading inside the interval; interval half-width relative to it.
    pub divergence_interval: Vec<(bool, f64)>,
    /// Where each structure's FD flutter point sits in the trained range
    /// ([`study::range_position`] of its v_r: 0 the middle, 1 an end).
    pub fd_position: Vec<f64>,
    /// The same for the bridge.
    pub bridge_position: Vec<f64>,
    /// The Great Belt bridge: relative errors [U, f] (one entry).
    pub bridge: Vec<[f64; 2]>,
    /// The bridge: oracle U inside the interval; interval half-width relative to U.
    pub bridge_interval: Vec<(bool, f64)>,
    /// The bridge: within the bands another mode can flutter first.
    pub bridge_other_mode: Vec<bool>,
    /// TD relative errors [U, f] and TD f vs FD f of the same model.
    pub td: Vec<[f64; 2]>,
    pub td_vs_fd_f: Vec<f64>,
    pub td_interval: Vec<(bool, f64)>,
    /// Per structure: whether the TD answer warned of a static deflection near U_cr
    /// ([`aeroelm::dynamics::search::DEFLECTION_WARNING`]).
    pub td_deflected: Vec<bool>,
    pub seconds: f64,
    /// The selection's (N_n, lambda) per component.
    pub choice: String,
}

pub fn pct(v: [f64; 2]) -> String {
    format!("{:.2} % / {:.2} %", 100.0 * v[0], 100.0 * v[1])
}

pub fn report(label: &str, scores: &[&Scores]) {
    let col = |f: &dyn Fn(&Scores) -> Vec<f64>| -> Vec<f64> {
        scores.iter().flat_map(|s| f(s)).map(f64::abs).collect()
    };
    let share = |f: &dyn Fn(&Scores) -> Vec<(bool, f64)>| {
        let v: Vec<(bool, f64)> = scores.iter().flat_map(|s| f(s)).collect();
        let hits = v.iter().filter(|x| x.0).count() as f64 / v.len().max(1) as f64;
        let w: Vec<f64> = v.iter().map(|x| x.1).filter(|w| w.is_finite()).collect();
        let open = v.iter().filter(|x| !x.1.is_finite()).count();
        format!(
            "contains oracle {:.0} %, half-width {} ({open} open)",
            100.0 * hits,
            if w.is_empty() {
                "-".into()
            } else {
                pct(study::median_p90(&w))
            }
        )
    };
    println!("== {label} (median / 90th percentile over cases) ==");
    println!(
        "per-case median TF error: {}",
        pct(study::median_p90(&col(&|s| vec![s.tf[0]])))
    );
    println!(
        "per-case max TF error:    {}",
        pct(study::median_p90(&col(&|s| vec![s.tf[1]])))
    );
    for (end, name) in ["smallest", "largest"].into_iter().enumerate() {
        println!(
            "at the {name} trained amplitudes, median TF error {}, max {}",
            pct(study::median_p90(&col(&|s| vec![s.tf_at_extremes[end][0]]))),
            pct(study::median_p90(&col(&|s| vec![s.tf_at_extremes[end][1]])))
        );
    }
    let cov = col(&|s| vec![s.coverage]);
    println!(
        "band coverage: mean {:.1} %, lowest {:.1} %; half-width / error: median {:.2}",
        100.0 * cov.iter().sum::<f64>() / cov.len() as f64,
        100.0 * cov.iter().copied().fold(1.0, f64::min),
        study::median_p90(&col(&|s| vec![s.width_ratio]))[0]
    );
    let outside = |outer: usize| {
        let [out, all] = (scores.iter()).fold([0, 0], |[o, a], s| {
            [o + s.outside[outer][0], a + s.outside[outer][1]]
        });
        100.0 * out as f64 / all.max(1) as f64
    };
    println!(
        "outside the band: {:.1} % of the points in the inner 80 % of the trained range, {:.1} % in its outer 20 %",
        outside(0),
        outside(1)
    );
    // One method's |U_cr| and |f_cr| errors over the structures of every case.
    let flutter = |method: &str, errors: &dyn Fn(&Scores) -> &Vec<[f64; 2]>| {
        for (k, what) in ["U_cr", "f_cr"].into_iter().enumerate() {
            let e = col(&|s| errors(s).iter().map(|e| e[k]).collect());
            println!("|{what}| {method}: {}", pct(study::median_p90(&e)));
        }
    };
    flutter("FD", &|s| &s.fd);
    println!("U_cr interval FD: {}", share(&|s| s.fd_interval.clone()));
    println!(
        "|U_div|: {}; its interval: {}",
        pct(study::median_p90(&col(&|s| s.divergence.clone()))),
        share(&|s| s.divergence_interval.clone())
    );
    flutter("bridge", &|s| &s.bridge);
    println!(
        "U_cr interval bridge: {}",
        share(&|s| s.bridge_interval.clone())
    );
    let other: Vec<bool> = scores
        .iter()
        .flat_map(|s| s.bridge_other_mode.clone())
        .collect();
    println!(
        "bridge: another mode can flutter first within the bands in {} of {} samplings",
        other.iter().filter(|o| **o).count(),
        other.len()
    );
    if scores.iter().any(|s| !s.td.is_empty()) {
        flutter("TD", &|s| &s.td);
        println!(
            "|f TD - f FD|: {}",
            pct(study::median_p90(&col(&|s| s.td_vs_fd_f.clone())))
        );
        println!("U_cr interval TD: {}", share(&|s| s.td_interval.clone()));
        let deflected: Vec<bool> = scores.iter().flat_map(|s| s.td_deflected.clone()).collect();
        println!(
            "TD static deflection warned: {} of {} pairs",
            deflected.iter().filter(|d| **d).count(),
            deflected.len()
        );
    }
}
