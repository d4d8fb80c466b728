//! Every bundled controller, exported to MATLAB .fis and imported back, gives the same
//! outputs on a grid inside its input ranges: to the last bits, because .fis lists a rule's
//! propositions in input order, and a product of four memberships taken in another order
//! can round differently (motion: `behaviour, d_it, d_front, phi` becomes
//! `behaviour, d_it, phi, d_front`), so the check is 1e-12 of the output range. (.fis has no `lock-range` and no
//! default value, so inputs outside the ranges and rows where no rule fires are not part of
//! the promise; the grid checks that the latter stay "no rule fired".)

use fuzzynav::fuzzy::{Engine, Outcome};
use fuzzynav::nav::ControllerKind;

#[test]
fn bundled_controllers_survive_fis_export_and_import() {
    for kind in ControllerKind::ALL {
        let original = Engine::from_fll(kind.default_fll()).expect("bundled controller");
        let fis = original
            .to_fis()
            .unwrap_or_else(|e| panic!("{}: {e}", kind.name()));
        let back = Engine::from_fis(&fis).unwrap_or_else(|e| panic!("{}: {e}\n{fis}", kind.name()));
        assert_eq!(back.rules().len(), original.rules().len());
        let n_in = original.inputs().len();
        let n_out = original.outputs().len();
        let (mut s1, mut s2) = (original.scratch(), back.scratch());
        let (mut y1, mut y2) = (vec![0.0; n_out], vec![0.0; n_out]);
        let steps = 9usize;
        let mut checked = 0;
        for code in 0..steps.pow(n_in as u32) {
            let mut c = code;
            let x: Vec<f64> = original
                .inputs()
                .iter()
                .map(|v| {
                    let (lo, hi) = v.range();
                    let k = c % steps;
                    c /= steps;
                    lo + (hi - lo) * (k as f64 + 0.37) / steps as f64
                })
                .collect();
            original.evaluate(&x, &mut y1, &mut s1);
            back.evaluate(&x, &mut y2, &mut s2);
            for o in 0..n_out {
                if s1.outcomes()[o] == Outcome::Defuzzified {
                    let (lo, hi) = original.outputs()[o].range();
                    assert!(
                        (y1[o] - y2[o]).abs() <= 1e-12 * (hi - lo),
                        "{} {x:?} output {o}: {} vs {}",
                        kind.name(),
                        y1[o],
                        y2[o]
                    );
                    checked += 1;
                } else {
                    assert_eq!(s2.outcomes()[o], s1.outcomes()[o]);
                }
            }
        }
        assert!(
            checked > 100,
            "{}: only {checked} values compared",
            kind.name()
        );
    }
}
