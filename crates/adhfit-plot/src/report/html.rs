//! The report's one file ([`report_html`]): the HTML skeleton of `assets/report.html` with the
//! styles, the page's data (JSON in a `<script type="application/json">`) and the scripts put
//! in its `@@NAME@@` slots; and its writing into a directory with `map.csv` beside it
//! ([`write_report`]), both under temporary names and renamed at the end, so a failure leaves
//! what was there before.

use std::path::Path;

use adhfit_afm::io::Staged;
use adhfit_core::error::{Error, Result};

use crate::report::page::Page;

/// The skeleton, with the slots `@@TITLE@@`, `@@CSS@@`, `@@DATA@@` and `@@JS@@`.
const TEMPLATE: &str = include_str!("assets/report.html");
/// The styles.
const CSS: &str = include_str!("assets/report.css");
/// The scripts, in the order they run: formatting, charts, the data's decoding, the map, the
/// histogram, the curve panel, the page.
const SCRIPTS: [&str; 7] = [
    include_str!("assets/format.js"),
    include_str!("assets/chart.js"),
    include_str!("assets/data.js"),
    include_str!("assets/map.js"),
    include_str!("assets/hist.js"),
    include_str!("assets/curve.js"),
    include_str!("assets/main.js"),
];

/// `s` as HTML text.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The report of `page` as one HTML document.
///
/// # Errors
/// [`Error::Fit`] if the page cannot be serialised (it always can).
pub fn report_html(page: &Page) -> Result<String> {
    // Inside a script element only `</script` could end it early: `<` is escaped in the JSON
    // text (it can only stand in its strings), which JSON.parse reads back as `<`.
    let data = serde_json::to_string(page)
        .map_err(|e| Error::Fit(format!("serialising the report's data: {e}")))?
        .replace('<', "\\u003c");
    let mut out = String::with_capacity(data.len() + 200_000);
    for (k, part) in TEMPLATE.split("@@").enumerate() {
        match (k % 2, part) {
            (0, text) => out.push_str(text),
            (_, "TITLE") => out.push_str(&escape(&page.title)),
            (_, "CSS") => out.push_str(CSS),
            (_, "DATA") => out.push_str(&data),
            (_, "JS") => {
                for s in SCRIPTS {
                    out.push_str(s);
                    out.push('\n');
                }
            }
            (_, other) => out.push_str(other),
        }
    }
    Ok(out)
}

/// Writes the report of `page` into `dir` (created if missing) as `index.html`, and `map_csv`
/// beside it as `map.csv` where given; each is written under a temporary name and both are
/// renamed into place once both are written.
///
/// # Errors
/// [`Error::Io`] naming the directory or the file that could not be created or written.
pub fn write_report(dir: &Path, page: &Page, map_csv: Option<&[u8]>) -> Result<()> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let html = report_html(page)?;
    let mut staged = Vec::new();
    let files = [("map.csv", map_csv), ("index.html", Some(html.as_bytes()))];
    for (name, bytes) in files {
        let Some(bytes) = bytes else { continue };
        let path = dir.join(name);
        let s = Staged::new(&path);
        std::fs::write(&s.tmp, bytes).map_err(io(&path))?;
        staged.push(s);
    }
    staged.into_iter().try_for_each(Staged::commit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::page::Setting;
    use adhfit_fit::{BatchRow, Status, Verdict};

    #[test]
    fn the_document_holds_its_page_whole_and_nothing_can_end_its_script_early() {
        let rows = vec![BatchRow {
            file: "a</script><b>&\"x#3".into(),
            index: 3,
            status: Status::Failed,
            verdict: Verdict::Failed,
            error: Some("cut </script> short".into()),
            x_m: Some(1e-6),
            y_m: Some(2e-6),
            grid: Some([0, 0]),
            grid_size: None,
            values: None,
            report: None,
        }];
        let settings = vec![Setting {
            name: "command".into(),
            value: "adhfit fit a --report r".into(),
        }];
        let page = Page::of_batch(
            "a</script>",
            &rows,
            &[None],
            &["E".into()],
            settings,
            Some("map.csv"),
        )
        .unwrap();
        let html = report_html(&page).unwrap();
        assert!(!html.contains("@@"), "every slot filled");
        // One data script, whose text is the page's JSON: it parses back to the same page.
        let open = "<script type=\"application/json\" id=\"adhfit-data\">";
        let start = html.find(open).unwrap() + open.len();
        let end = start + html[start..].find("</script>").unwrap();
        let back: Page = serde_json::from_str(&html[start..end]).unwrap();
        assert_eq!(back, page);
        assert_eq!(
            back.curves.reasons[0],
            vec!["error: cut </script> short".to_string()]
        );
        // The title is HTML-escaped; the scripts and styles are inside.
        assert!(html.contains("<title>a&lt;/script&gt; · adhfit report</title>"));
        assert_eq!(html.matches("<script").count(), 2);
        assert!(html.contains("class HeatMap") && html.contains("--focus"));
    }
}
