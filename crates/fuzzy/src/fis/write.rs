//! Writing an engine as a `.fis` file, refusing what the format cannot say.

use std::fmt::Write as _;

use super::super::engine::{Defuzzifier, Engine};
use super::super::terms::fmt_num;
use super::membership::mf_of;
use super::rules::flat;
use super::{FisExportError, snorm_name, tnorm_name};

impl Engine {
    /// Exports to MATLAB `.fis`. Fails when the engine does not fit the format: outputs with
    /// different defuzzifiers or aggregations, rules that are not a flat `and` or `or` of
    /// `x is [not] t` propositions (one per input), hedges other than `not`.
    pub fn to_fis(&self) -> Result<String, FisExportError> {
        let Some(first) = self.outputs.first() else {
            return Err(FisExportError::NoOutput);
        };
        for o in &self.outputs {
            if o.defuzzifier.name() != first.defuzzifier.name()
                || o.aggregation != first.aggregation
            {
                return Err(FisExportError::OutputsDiffer {
                    first: first.name.clone(),
                    other: o.name.clone(),
                });
            }
        }
        let sugeno = first.defuzzifier.is_weighted();
        let defuzz = match first.defuzzifier {
            Defuzzifier::Centroid { .. } => "centroid",
            Defuzzifier::Bisector { .. } => "bisector",
            Defuzzifier::MeanOfMaximum { .. } => "mom",
            Defuzzifier::SmallestOfMaximum { .. } => "som",
            Defuzzifier::LargestOfMaximum { .. } => "lom",
            Defuzzifier::WeightedAverage => "wtaver",
            Defuzzifier::WeightedSum => "wtsum",
        };
        let b = &self.block;
        let mut s = String::new();
        let _ = writeln!(s, "[System]");
        let _ = writeln!(s, "Name='{}'", self.name.replace('\'', ""));
        let _ = writeln!(s, "Type='{}'", if sugeno { "sugeno" } else { "mamdani" });
        let _ = writeln!(s, "Version=2.0");
        let _ = writeln!(s, "NumInputs={}", self.inputs.len());
        let _ = writeln!(s, "NumOutputs={}", self.outputs.len());
        let _ = writeln!(s, "NumRules={}", self.rules.len());
        let _ = writeln!(s, "AndMethod='{}'", b.conjunction.map_or("min", tnorm_name));
        let _ = writeln!(s, "OrMethod='{}'", b.disjunction.map_or("max", snorm_name));
        let _ = writeln!(
            s,
            "ImpMethod='{}'",
            b.implication.map_or("prod", tnorm_name)
        );
        let agg = match first.aggregation {
            Some(a) => snorm_name(a),
            None => "sum",
        };
        let _ = writeln!(s, "AggMethod='{agg}'");
        let _ = writeln!(s, "DefuzzMethod='{defuzz}'");
        let vars = self
            .inputs
            .iter()
            .map(|v| ("Input", &v.name, v.range, &v.terms))
            .chain(
                self.outputs
                    .iter()
                    .map(|v| ("Output", &v.name, v.range, &v.terms)),
            );
        let mut counts = [0usize; 2];
        for (section, name, range, terms) in vars {
            let c = &mut counts[usize::from(section == "Output")];
            *c += 1;
            let _ = writeln!(s, "\n[{section}{c}]");
            let _ = writeln!(s, "Name='{name}'");
            let _ = writeln!(s, "Range=[{} {}]", fmt_num(range.0), fmt_num(range.1));
            let _ = writeln!(s, "NumMFs={}", terms.len());
            for (k, t) in terms.iter().enumerate() {
                let Some((mf, p)) = mf_of(&t.shape) else {
                    return Err(FisExportError::Term {
                        term: t.name.clone(),
                    });
                };
                let p: Vec<String> = p.iter().map(|v| fmt_num(*v)).collect();
                let _ = writeln!(s, "MF{}='{}':'{mf}',[{}]", k + 1, t.name, p.join(" "));
            }
        }
        let _ = writeln!(s, "\n[Rules]");
        for (ri, r) in self.rules.iter().enumerate() {
            let mut ante = vec![0i64; self.inputs.len()];
            let mut or = None;
            if let Some(root) = r.nodes.len().checked_sub(1) {
                flat(&r.nodes, root, &mut or, &mut ante).map_err(|problem| {
                    FisExportError::Rule {
                        number: ri + 1,
                        text: r.text.clone(),
                        problem,
                    }
                })?;
            }
            let mut cons = vec![0i64; self.outputs.len()];
            for c in &r.consequents {
                cons[c.output] = c.term as i64 + 1;
            }
            let a: Vec<String> = ante.iter().map(i64::to_string).collect();
            let c: Vec<String> = cons.iter().map(i64::to_string).collect();
            let _ = writeln!(
                s,
                "{}, {} ({}) : {}",
                a.join(" "),
                c.join(" "),
                fmt_num(r.weight),
                if or == Some(true) { 2 } else { 1 }
            );
        }
        Ok(s)
    }
}
