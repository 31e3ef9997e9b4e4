//! CSV text for the data behind each figure: a header line, then one line per row, with fields
//! quoted only when they need it (RFC 4180).

/// The CSV text of `rows` under `headers`, each line ended by `\n`.
///
/// A field that holds a comma, a double quote or a line break is quoted, with its quotes
/// doubled. Rows are written as given: callers keep them as wide as `headers`.
///
/// ```
/// let text = xtask_figures::csv::to_string(&["n", "label"], [["1", "a, b"], ["2", "c"]]);
/// assert_eq!(text, "n,label\n1,\"a, b\"\n2,c\n");
/// ```
pub fn to_string<Rows, Row, Field>(headers: &[&str], rows: Rows) -> String
where
    Rows: IntoIterator<Item = Row>,
    Row: IntoIterator<Item = Field>,
    Field: AsRef<str>,
{
    let mut out = String::new();
    write_line(&mut out, headers.iter());
    for row in rows {
        write_line(&mut out, row);
    }
    out
}

fn write_line<Field: AsRef<str>>(out: &mut String, fields: impl IntoIterator<Item = Field>) {
    for (index, field) in fields.into_iter().enumerate() {
        if index > 0 {
            out.push(',');
        }
        push_field(out, field.as_ref());
    }
    out.push('\n');
}

fn push_field(out: &mut String, field: &str) {
    if field.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&field.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(field);
    }
}

#[cfg(test)]
mod tests {
    use super::to_string;

    #[test]
    fn plain_fields_are_written_as_they_are() {
        let rows = vec![
            vec!["10".to_owned(), "0.15".to_owned()],
            vec!["20".to_owned(), "-1e-3".to_owned()],
        ];
        assert_eq!(
            to_string(&["obstacles", "seconds"], &rows),
            "obstacles,seconds\n10,0.15\n20,-1e-3\n"
        );
    }

    #[test]
    fn fields_with_commas_quotes_or_newlines_are_quoted() {
        let text = to_string(
            &["item", "note"],
            [
                ["a,b", "say \"hi\""],
                ["line\nbreak", ""],
                ["plain", "cr\r"],
            ],
        );
        assert_eq!(
            text,
            "item,note\n\"a,b\",\"say \"\"hi\"\"\"\n\"line\nbreak\",\nplain,\"cr\r\"\n"
        );
    }

    #[test]
    fn no_rows_gives_the_header_alone() {
        assert_eq!(to_string(&["x"], Vec::<Vec<String>>::new()), "x\n");
    }
}
