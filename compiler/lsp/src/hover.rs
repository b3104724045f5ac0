//! Hovers: a term's shape and numbers with a sketch, a variable's range and terms, a
//! setting's meaning and unit, a RULETABLE cell's expanded rule, a controller's law, a
//! block's outline.

mod settings;
mod sketch;

use fcl_compiler::units;
use fcl_lang::ast::{
    DataBlock, DataItem, Expr, FbMember, File, Item, RuleBlockItem, RuleTable, Setting, Span,
    Value, VarItem,
};
use fcl_runtime::fuzzy::FuzzySystem;

use crate::analysis::Analysis;
use crate::index::Key;

/// Markdown for the thing at byte `offset`, with the span it describes.
pub fn hover(analysis: &Analysis, text: &str, offset: usize) -> Option<(Span, String)> {
    let file = analysis.file.as_ref()?;
    if let Some(found) = rule_table_cell(file, offset) {
        return Some(found);
    }
    if let Some(found) = setting_key(file, text, offset) {
        return Some(found);
    }
    if let Some(found) = controller_law(file, offset) {
        return Some(found);
    }
    let occurrence = analysis.index.at(offset)?;
    let markdown = match &occurrence.key {
        Key::Term { block, var, term } => term_hover(analysis, block, var, term)?,
        Key::Var { block, var } => var_hover(analysis, block, var)?,
        Key::Block(name) => block_hover(analysis, file, name)?,
        Key::Import(path) => {
            format!("IMPORT `{path}`: its blocks are in scope here (go to definition opens it)")
        }
    };
    Some((occurrence.span, markdown))
}

fn range_of(system: &FuzzySystem, var: &str) -> Option<(f64, f64, Vec<String>, &'static str)> {
    if let Some(v) = system.inputs.iter().find(|v| v.name == var) {
        let names = v.terms.iter().map(|t| t.name.clone()).collect();
        return Some((v.min, v.max, names, "input"));
    }
    let v = system.outputs.iter().find(|v| v.name == var)?;
    let names = v.terms.iter().map(|t| t.name.clone()).collect();
    Some((v.min, v.max, names, "output"))
}

fn term_hover(analysis: &Analysis, block: &str, var: &str, term: &str) -> Option<String> {
    let Some(system) = analysis.system(block) else {
        return Some(format!(
            "term `{term}` of `{var}` (fix the file's errors to see its shape)"
        ));
    };
    let terms = system
        .inputs
        .iter()
        .find(|v| v.name == var)
        .map(|v| (&v.terms, v.min, v.max))
        .or_else(|| {
            let v = system.outputs.iter().find(|v| v.name == var)?;
            Some((&v.terms, v.min, v.max))
        })?;
    let (terms, min, max) = terms;
    let named = terms.iter().find(|t| t.name == term)?;
    let height = if named.height == 1.0 {
        String::new()
    } else {
        format!(", height {}", named.height)
    };
    Some(format!(
        "term `{term}` of `{var}`: `{:?}`{height}\n\n```text\n{}\n```",
        named.term,
        sketch::sketch(named, min, max)
    ))
}

fn var_hover(analysis: &Analysis, block: &str, var: &str) -> Option<String> {
    let Some(system) = analysis.system(block) else {
        return Some(format!(
            "variable `{var}` (fix the file's errors to see its range)"
        ));
    };
    let (min, max, names, kind) = range_of(system, var)?;
    Some(format!(
        "{kind} `{var}` of `{block}`: range [{min}, {max}], terms {}",
        names.join(", ")
    ))
}

fn block_hover(analysis: &Analysis, file: &File, name: &str) -> Option<String> {
    if let Some(system) = analysis.system(name) {
        let names = |vars: Vec<&str>| vars.join(", ");
        let rules: usize = system.rule_blocks.iter().map(|b| b.rules.len()).sum();
        return Some(format!(
            "FUNCTION_BLOCK `{name}`: inputs {}; outputs {}; {rules} rules",
            names(system.inputs.iter().map(|v| v.name.as_str()).collect()),
            names(system.outputs.iter().map(|v| v.name.as_str()).collect()),
        ));
    }
    let block = file.data_blocks().find(|b| b.name.name == name)?;
    let law = law_of(block)
        .map(|(_, law)| format!("\n\n{law}"))
        .unwrap_or_default();
    Some(format!("{} `{name}`{law}", block.kind.name))
}

/// The law a CONTROLLER's statement keyword selects.
fn law(keyword: &str) -> Option<&'static str> {
    Some(match keyword.to_ascii_uppercase().as_str() {
        "PASSIVE" => "passive: no actuator force, f = 0 (springs and dampers only)",
        "SKYHOOK" => "skyhook: f = -C_SKY · ż_body at each corner",
        "PID" => "PID: f = KP·e + KI·∫e dt + KD·de/dt on the corner's body velocity error e",
        "FUZZY" => {
            "fuzzy: f = OUTPUT_SCALE · FB(k_e·e, k_ec·ė), the function block's map of the scaled error and its rate"
        }
        "FUZZY_PID" => {
            "fuzzy-PID (eq. 7): K' = K + α·ΔK for K in {Kp, Ki, Kd}, ΔK from the function block of (k_e·e, k_ec·ė), then f = Kp'·e + Ki'·∫e dt + Kd'·de/dt"
        }
        "LQ" => {
            "LQ: f = G_x·x + G_r·r, the state feedback that minimises the WEIGHTS' quadratic cost"
        }
        _ => return None,
    })
}

fn law_of(block: &DataBlock) -> Option<(Span, &'static str)> {
    if !block.kind.name.eq_ignore_ascii_case("CONTROLLER") {
        return None;
    }
    block.items.iter().find_map(|item| match item {
        DataItem::Statement(s) => law(&s.keyword.name).map(|l| (s.keyword.span, l)),
        DataItem::Setting(_) => None,
    })
}

fn controller_law(file: &File, offset: usize) -> Option<(Span, String)> {
    file.data_blocks().find_map(|block| {
        let (span, law) = law_of(block)?;
        (span.start <= offset && offset <= span.end).then(|| (span, law.to_string()))
    })
}

fn every_setting(file: &File) -> Vec<&Setting> {
    let mut all = Vec::new();
    for item in &file.items {
        match item {
            Item::FunctionBlock(block) => {
                for member in &block.members {
                    match member {
                        FbMember::Fuzzify(s) | FbMember::Defuzzify(s) => {
                            all.extend(s.items.iter().filter_map(|i| match i {
                                VarItem::Setting(s) => Some(s),
                                VarItem::Term(_) => None,
                            }))
                        }
                        FbMember::RuleBlock(r) => {
                            all.extend(r.items.iter().filter_map(|i| match i {
                                RuleBlockItem::Setting(s) => Some(s),
                                _ => None,
                            }))
                        }
                        FbMember::Options(o) => all.extend(&o.settings),
                        FbMember::Vars(_) => {}
                    }
                }
            }
            Item::Data(block) => all.extend(block.items.iter().filter_map(|i| match i {
                DataItem::Setting(s) => Some(s),
                DataItem::Statement(_) => None,
            })),
            Item::Import(_) => {}
        }
    }
    all
}

fn setting_key(file: &File, text: &str, offset: usize) -> Option<(Span, String)> {
    let setting = every_setting(file)
        .into_iter()
        .find(|s| s.key.span.start <= offset && offset <= s.key.span.end)?;
    let key = &text[setting.key.span.range()];
    let (meaning, unit) = settings::meaning(key)?;
    let mut out = format!("`{key}`: {meaning}");
    if let Some(unit) = unit {
        out.push_str(&format!("\n\nunit: {unit}"));
    }
    if let Value::Expr(Expr::Number {
        value,
        unit: Some(written),
        ..
    }) = &setting.value
        && let Ok((scale, dim)) = units::to_si(written)
    {
        out.push_str(&format!(
            "\n\nwritten value in SI: {} {}",
            scale.apply(*value),
            si_unit(dim)
        ));
    }
    Some((setting.key.span, out))
}

fn si_unit(dim: units::Dimension) -> String {
    let parts: Vec<String> = [("kg", dim.mass), ("m", dim.length), ("s", dim.time)]
        .iter()
        .filter(|(_, p)| *p != 0)
        .map(|(s, p)| {
            if *p == 1 {
                s.to_string()
            } else {
                format!("{s}^{p}")
            }
        })
        .collect();
    parts.join("·")
}

fn rule_table_cell(file: &File, offset: usize) -> Option<(Span, String)> {
    let within = |s: Span| s.start <= offset && offset <= s.end;
    for block in file.function_blocks() {
        for member in &block.members {
            let FbMember::RuleBlock(rules) = member else {
                continue;
            };
            for item in &rules.items {
                let RuleBlockItem::RuleTable(table) = item else {
                    continue;
                };
                if !within(table.span) {
                    continue;
                }
                for row in &table.rows {
                    for (col, cell) in row.cells.iter().enumerate() {
                        if within(cell.span) {
                            return Some((cell.span, cell_rule(table, &row.term.name, col, cell)));
                        }
                    }
                }
            }
        }
    }
    None
}

fn cell_rule(
    table: &RuleTable,
    row: &str,
    col: usize,
    cell: &fcl_lang::ast::RuleTableCell,
) -> String {
    let column = table.columns.get(col).map_or("?", |c| c.name.as_str());
    let conclusions: Vec<String> = table
        .outputs
        .iter()
        .zip(&cell.terms)
        .filter_map(|(out, term)| Some(format!("{} IS {}", out.name, term.as_ref()?.name)))
        .collect();
    let condition = format!(
        "IF {} IS {row} AND {} IS {column}",
        table.row_var.name, table.col_var.name
    );
    if conclusions.is_empty() {
        format!("cell ({row}, {column}) is `-`: no rule for `{condition}`")
    } else {
        format!(
            "RULETABLE cell ({row}, {column}):\n\n```fcl\n{condition} THEN {};\n```",
            conclusions.join(", ")
        )
    }
}
