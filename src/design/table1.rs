//! Supplementary Table 1: bending angle and actuation
//! speed of the nine underwater DEA robots the SI cites, as the SI prints
//! them. `~` in the SI marks an estimate: it is kept in the `*_text`
//! fields verbatim and as the `*_estimated` flags; `N/A` is `None`. The
//! note is the SI's, word for word; the citation is its reference list.

/// One row of Supplementary Table 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// The reference as the SI labels it: "Li et al. \[1\]".
    pub label: &'static str,
    /// The SI's reference number.
    pub reference: u8,
    /// The bending angle cell as printed ("~34.0", "N/A").
    pub bending_angle_text: &'static str,
    /// Its value, deg (None for N/A).
    pub bending_angle_deg: Option<f64>,
    /// The SI marks it `~` (estimated from the tip deflection).
    pub bending_angle_estimated: bool,
    /// The actuation speed cell as printed.
    pub speed_text: &'static str,
    /// Its value, %/s (None for N/A).
    pub speed_pct_per_s: Option<f64>,
    pub speed_estimated: bool,
    /// The SI's note ("" when it gives none).
    pub note: &'static str,
    /// The reference, from the SI's list.
    pub citation: &'static str,
}

const FREQ: &str = "Actuation speed is estimated from the driving frequency.";
const TIP: &str =
    "Bending angle and actuation speed are estimated from the tip deflection and the driving frequency.";

const fn row(
    label: &'static str,
    reference: u8,
    angle: (&'static str, Option<f64>, bool),
    speed: (&'static str, Option<f64>, bool),
    note: &'static str,
    citation: &'static str,
) -> Row {
    Row {
        label,
        reference,
        bending_angle_text: angle.0,
        bending_angle_deg: angle.1,
        bending_angle_estimated: angle.2,
        speed_text: speed.0,
        speed_pct_per_s: speed.1,
        speed_estimated: speed.2,
        note,
        citation,
    }
}

/// Supplementary Table 1, in the SI's order.
pub const TABLE1: [Row; 9] = [
    row("Li et al. [1]", 1, ("10.2", Some(10.2), false), ("~102.0", Some(102.0), true), FREQ,
        "Li, T. et al. Fast-moving soft electronic fish. Sci. Adv. 3, 1–7 (2017)."),
    row("Cheng et al. [2]", 2, ("N/A", None, false), ("N/A", None, false), "",
        "Cheng, T. et al. Untethered soft robotic jellyfish. Smart Mater. Struct. 28, 015019 (2019)."),
    row("Christianson et al. [3]", 3, ("~34.0", Some(34.0), true), ("~13.6", Some(13.6), true), TIP,
        "Christianson, C. et al. Jellyfish-Inspired Soft Robot Driven by Fluid Electrode Dielectric Organic Robotic Actuators. Front. Robot. AI 6, 1–11 (2019)."),
    row("Kusama et al. [4]", 4, ("21.8", Some(21.8), false), ("~21.8", Some(21.8), true), FREQ,
        "Kusama, K. et al. Electrically Driven, Bioluminescent Compliant Devices for Soft Robotics. ACS Appl. Mater. Interfaces 17, 11248–11258 (2025)."),
    row("Li et al. [5]", 5, ("6.3", Some(6.3), false), ("~6.3", Some(6.3), true), FREQ,
        "Li, G. et al. Self-powered soft robot in the Mariana Trench. Nature 591, 66–71 (2021)."),
    row("Wang et al. [6]", 6, ("48.0", Some(48.0), false), ("~74.0", Some(74.0), true), FREQ,
        "Wang, R. et al. Soft Manta Ray Robot Based on Bilateral Bionic Muscle Actuator. IEEE Robot. Autom. Lett. 9, 7723–7730 (2024)."),
    row("Shintake et al. [7]", 7, ("~12.6", Some(12.6), true), ("~12.6", Some(12.6), true), TIP,
        "Shintake, J., Cacucciolo, V., Shea, H. & Floreano, D. Soft Biomimetic Fish Robot Made of Dielectric Elastomer Actuators. Soft Robot. 5, 466–474 (2018)."),
    row("Wang et al. [8]", 8, ("40.0", Some(40.0), false), ("~80.0", Some(80.0), true), FREQ,
        "Wang, R. et al. Fast-Swimming Soft Robotic Fish Actuated by Bionic Muscle. Soft Robot. 11, 845–856 (2024)."),
    row("Zhang et al. [9]", 9, ("5.0", Some(5.0), false), ("~50.0", Some(50.0), true), FREQ,
        "Zhang, C. W. et al. Manta Ray Inspired Soft Robot Fish with Tough Hydrogels as Structural Elements. ACS Appl. Mater. Interfaces 14, 52430–52439 (2022)."),
];

/// The label of this design's row beside them.
pub const THIS_DESIGN: &str = "this design";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nine_rows_each_with_its_source_label() {
        assert_eq!(TABLE1.len(), 9);
        for (i, r) in TABLE1.iter().enumerate() {
            assert_eq!(r.reference as usize, i + 1);
            assert!(
                r.label.ends_with(&format!("et al. [{}]", i + 1)),
                "{}",
                r.label
            );
            assert!(!r.citation.is_empty());
            // The printed cell and the parsed value agree; `~` is the flag.
            for (text, v, est) in [
                (
                    r.bending_angle_text,
                    r.bending_angle_deg,
                    r.bending_angle_estimated,
                ),
                (r.speed_text, r.speed_pct_per_s, r.speed_estimated),
            ] {
                assert_eq!(est, text.starts_with('~'), "{}", r.label);
                assert_eq!(
                    v,
                    text.trim_start_matches('~').parse::<f64>().ok(),
                    "{}",
                    r.label
                );
            }
            // An estimate carries the SI's note saying how.
            if r.bending_angle_estimated || r.speed_estimated {
                assert!(r.note.contains("estimated"), "{}", r.label);
            }
        }
        let estimated = TABLE1.iter().filter(|r| r.bending_angle_estimated).count();
        assert_eq!(estimated, 2); // Christianson [3], Shintake [7]
    }
}
