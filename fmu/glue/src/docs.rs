//! Documentation generated from a variable table: Markdown and HTML tables, each archive's
//! `documentation/` files, and the replacement of a generated section of a README between markers.

use crate::description::{guid, start_value, xml_escape};
use crate::model::Model;
use crate::variables::{Access, Variable};

/// Column titles of the variable tables.
const COLUMNS: [&str; 8] = ["vr", "name", "causality", "variability", "type", "unit", "start", "description"];

/// The cells of one table row.
fn row<M: Model>(model: &M, v: &Variable<M>) -> [String; 8] {
    let ty = match &v.access {
        Access::Enumeration { ty, .. } => format!("Enumeration ({})", ty.name),
        other => other.type_name().to_string(),
    };
    let start = match (&v.access, start_value(model, v)) {
        (Access::Enumeration { ty, .. }, Some(s)) => {
            let name = s.parse().ok().and_then(|n| ty.item(n)).unwrap_or("?");
            format!("{s} ({name})")
        }
        (_, Some(s)) => s,
        (_, None) => "(calculated)".to_string(),
    };
    [
        v.vr.to_string(),
        v.name.to_string(),
        v.causality.name().to_string(),
        v.variability.name().to_string(),
        ty,
        v.unit().unwrap_or("").to_string(),
        start,
        v.description.to_string(),
    ]
}

/// The variable table of `model` as Markdown, followed by its enumerations.
pub fn markdown_table<M: Model>(model: &M) -> String {
    let mut s = format!("| {} |\n|{}\n", COLUMNS.join(" | "), "---|".repeat(COLUMNS.len()));
    for v in model.variables().iter() {
        let cells = row(model, v);
        // Values as code; the description (last column), "(calculated)" and empty cells as they are.
        let cells: Vec<String> = cells
            .iter()
            .enumerate()
            .map(|(i, c)| if i == 7 || c.is_empty() || c.starts_with('(') { c.clone() } else { format!("`{c}`") })
            .collect();
        s.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    for ty in model.enum_types() {
        s.push_str(&format!("\nEnumeration `{}` ({}): {}.\n", ty.name, ty.description, ty.legend()));
    }
    s
}

/// Where the generated section inside `readme` between `start` and `end` markers is, if both are there.
fn section_range(readme: &str, start: &str, end: &str) -> Option<std::ops::Range<usize>> {
    let from = readme.find(start)? + start.len();
    Some(from..from + readme[from..].find(end)?)
}

/// The generated section inside `readme` between `start` and `end` markers, if both are there.
pub fn current_section<'a>(readme: &'a str, start: &str, end: &str) -> Option<&'a str> {
    section_range(readme, start, end).map(|range| &readme[range])
}

/// `readme` with the text between the `start` and `end` markers replaced by `section`; None if a marker
/// is missing.
pub fn replace_section(readme: &str, start: &str, end: &str, section: &str) -> Option<String> {
    let range = section_range(readme, start, end)?;
    Some(format!("{}{section}{}", &readme[..range.start], &readme[range.end..]))
}

/// `documentation/_main.html` of `model`: its description and variable table.
pub fn html_documentation<M: Model>(model: &M) -> String {
    let info = model.info();
    let mut rows = String::new();
    for v in model.variables().iter() {
        let cells: String = row(model, v).iter().map(|c| format!("<td>{}</td>", xml_escape(c))).collect();
        rows.push_str(&format!("<tr>{cells}</tr>\n"));
    }
    let header: String = COLUMNS.iter().map(|c| format!("<th>{c}</th>")).collect();
    let enums: String = model
        .enum_types()
        .iter()
        .map(|ty| format!("<p>Enumeration <code>{}</code>: {}.</p>\n", ty.name, xml_escape(&ty.legend())))
        .collect();
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title></head><body>\n<h1>{id}</h1>\n<p>{desc}</p>\n\
         <p>GUID <code>{guid}</code>, fosmc {version}. See README.md beside this file for the semantics, LICENSE.txt for \
         the licence.</p>\n<table border=\"1\">\n<tr>{header}</tr>\n{rows}</table>\n{enums}</body></html>\n",
        id = info.identifier,
        desc = xml_escape(&info.description),
        guid = guid(model),
        version = env!("CARGO_PKG_VERSION"),
    )
}

/// `documentation/README.md` of `model`, with `overview` (the semantics, in Markdown) before the table.
pub fn markdown_documentation<M: Model>(model: &M, overview: &str) -> String {
    let info = model.info();
    format!("# {}\n\n{}\n\n{overview}\n## Variables\n\n{}", info.identifier, info.description, markdown_table(model))
}
