//! Finds where a top-level field, a field nested in one (`parameters.tracking.range`), or the
//! k-th element of a top-level list, is written in the text of a RON or JSON scenario file, so
//! that validation problems can name a line.
//!
//! This is a scanner, not a parser: it splits the text into brackets, separators, keys and
//! other atoms, skipping strings, character literals and comments, and tracks bracket depth.
//! It runs on text that has already parsed, or (for [`unclosed_bracket`]) on the part of it
//! the parser read before its error, so it never has to report an error of its own; on text
//! it does not understand it finds nothing rather than something wrong.

use std::collections::BTreeMap;
use std::fmt;

/// A place in a text: 1-based line and 1-based column, counted in characters (as ron and
/// most editors count them).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct TextPosition {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, in characters.
    pub column: usize,
}

impl fmt::Display for TextPosition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

impl TextPosition {
    /// The byte offset of this position in `text` (the end of `text` when the position is
    /// past it).
    ///
    /// ```
    /// use uavplan_mission::TextPosition;
    ///
    /// let text = "(name: \"é\",\n world: 3)";
    /// assert_eq!(TextPosition { line: 1, column: 11 }.offset_in(text), 11);
    /// assert_eq!(TextPosition { line: 2, column: 2 }.offset_in(text), 14);
    /// ```
    pub fn offset_in(self, text: &str) -> usize {
        offset_of(text, self)
    }

    /// Where the value of the top-level field `field` begins, in RON (`world: (...)`) or JSON
    /// (`"world": {...}`) text.
    pub fn of_field(text: &str, field: &str) -> Option<TextPosition> {
        let tokens = tokenize(text);
        field_value_index(&tokens, field).map(|i| tokens[i].position)
    }

    /// Where the value of the field at `path` begins: `path[0]` a top-level field, each next
    /// one a field of the struct the one before holds (`["parameters", "tracking", "range"]`).
    /// A struct may be written with its name or in `Some(...)` (`tracking: Some((range: 5.0))`).
    /// `None` when any field on the way is not written.
    pub fn of_path(text: &str, path: &[&str]) -> Option<TextPosition> {
        let (first, rest) = path.split_first()?;
        let tokens = tokenize(text);
        let mut value = field_value_index(&tokens, first)?;
        for field in rest {
            value = inner_field_value_index(&tokens, value, field)?;
        }
        Some(tokens[value].position)
    }

    /// Where element `index` (from 0) of the list in top-level field `field` begins.
    pub fn of_element(text: &str, field: &str, index: usize) -> Option<TextPosition> {
        list_elements(&tokenize(text), field)?.get(index).copied()
    }
}

/// A text tokenized once, for the places of many fields and elements: each
/// [`TextPosition::of_element`] tokenizes the whole text, and a file with 20,000 problems took
/// minutes to locate them.
pub(crate) struct TextIndex {
    tokens: Vec<Token>,
    /// Where each element of the lists looked up so far begins, by field.
    lists: BTreeMap<String, Option<Vec<TextPosition>>>,
}

impl TextIndex {
    pub(crate) fn new(text: &str) -> TextIndex {
        TextIndex {
            tokens: tokenize(text),
            lists: BTreeMap::new(),
        }
    }

    /// [`TextPosition::of_field`].
    pub(crate) fn field(&self, field: &str) -> Option<TextPosition> {
        field_value_index(&self.tokens, field).map(|i| self.tokens[i].position)
    }

    /// [`TextPosition::of_element`].
    pub(crate) fn element(&mut self, field: &str, index: usize) -> Option<TextPosition> {
        let tokens = &self.tokens;
        self.lists
            .entry(field.to_owned())
            .or_insert_with(|| list_elements(tokens, field))
            .as_ref()?
            .get(index)
            .copied()
    }
}

/// Where each element of the list in top-level field `field` begins; `None` when the field
/// is not written or holds no list.
fn list_elements(tokens: &[Token], field: &str) -> Option<Vec<TextPosition>> {
    let open = field_value_index(tokens, field)?;
    if tokens[open].kind != TokenKind::Open('[') {
        return None;
    }
    // Walk the list at depth one below its bracket; an element starts at the first token
    // after the `[` or after a comma at that depth, unless that token closes the list.
    let mut depth = 0usize;
    let mut elements = Vec::new();
    let mut expecting_element = true;
    for token in &tokens[open + 1..] {
        match token.kind {
            TokenKind::Close(_) if depth == 0 => break,
            TokenKind::Comma if depth == 0 => {
                expecting_element = true;
                continue;
            }
            _ => {}
        }
        if expecting_element && depth == 0 {
            elements.push(token.position);
            expecting_element = false;
        }
        match token.kind {
            TokenKind::Open(_) => depth += 1,
            TokenKind::Close(_) => depth -= 1,
            _ => {}
        }
    }
    Some(elements)
}

/// The first position from `start` that is not blank (whitespace or a comment), but not past
/// `end`. ron starts the span of some errors at the blank before the value at fault (`name: 3`
/// is "Expected string" at the space after the colon), and this is where the value begins.
pub(crate) fn skip_blanks(text: &str, start: TextPosition, end: TextPosition) -> TextPosition {
    let end_offset = offset_of(text, end);
    let mut offset = offset_of(text, start);
    while offset < end_offset {
        let rest = &text[offset..];
        let skipped = if let Some(c) = rest.chars().next().filter(|c| c.is_whitespace()) {
            c.len_utf8()
        } else if rest.starts_with("//") {
            rest.find('\n').unwrap_or(rest.len())
        } else if rest.starts_with("/*") {
            block_comment_length(rest)
        } else {
            break;
        };
        offset += skipped;
    }
    position_of(text, offset.min(end_offset))
}

/// The length in bytes of the RON block comment (which nests) that `text` begins with.
fn block_comment_length(text: &str) -> usize {
    let mut depth = 0usize;
    let mut offset = 0;
    while offset < text.len() {
        let rest = &text[offset..];
        if rest.starts_with("/*") {
            depth += 1;
            offset += 2;
        } else if rest.starts_with("*/") {
            depth -= 1;
            offset += 2;
            if depth == 0 {
                return offset;
            }
        } else {
            offset += rest.chars().next().map_or(1, char::len_utf8);
        }
    }
    text.len()
}

/// The byte offset of `position` in `text` (its end when the position is past it).
pub(crate) fn offset_of(text: &str, position: TextPosition) -> usize {
    let mut at = TextPosition { line: 1, column: 1 };
    for (offset, c) in text.char_indices() {
        if at >= position {
            return offset;
        }
        if c == '\n' {
            at.line += 1;
            at.column = 1;
        } else {
            at.column += 1;
        }
    }
    text.len()
}

/// The position of byte `offset` of `text`.
pub(crate) fn position_of(text: &str, offset: usize) -> TextPosition {
    let before = &text[..offset];
    TextPosition {
        line: before.matches('\n').count() + 1,
        column: before.rsplit('\n').next().unwrap_or("").chars().count() + 1,
    }
}

/// A bracket left open, as the text at a parse error shows it ([`unclosed_bracket`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Unclosed {
    /// A closing bracket of another kind, `found`, stands at the error: `open` (opened at
    /// `at`) may be missing its closing bracket, or `found` is one too many.
    ClosedByAnother {
        open: char,
        at: TextPosition,
        found: char,
    },
    /// A field name with its colon (`targets:`) stands where the next entry of the list
    /// opened at `at` goes, after a finished entry: no entry of a list begins so, so the
    /// list's `]` is missing.
    FieldInList { at: TextPosition },
    /// A `(` that begins a struct (`(id: ...`) stands where the next field of the struct
    /// opened at `at` goes, and that struct is itself an entry of a list: the list's next
    /// entry has begun, so the struct's `)` is missing.
    EntryInStruct { at: TextPosition },
    /// The text ends at the error with `open` (opened at `at`) still open: the error stands
    /// past the last token, or at it (ron points at the last token it read when the text
    /// ends too soon, but also at a last token that is wrong in itself).
    AtEnd {
        open: char,
        at: TextPosition,
        error_at: LastToken,
    },
}

/// Where a parse error at the end of a text stands ([`Unclosed::AtEnd`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LastToken {
    /// Past the last token: only blanks and comments follow it.
    Past,
    /// At the last token, a bracket or a comma.
    Bracket,
    /// At the last token, a value or a name.
    Value,
}

/// The innermost bracket open at `position`, when what stands there shows that it was not
/// closed (see [`Unclosed`]); `None` otherwise.
///
/// The text before `position` is taken to have parsed (it is what the parser read before
/// its error), so its brackets pair up.
pub(crate) fn unclosed_bracket(text: &str, position: TextPosition) -> Option<Unclosed> {
    let tokens = tokenize(text);
    let mut open: Vec<(char, TextPosition)> = Vec::new();
    let mut here = 0;
    while let Some(token) = tokens.get(here).filter(|token| token.position < position) {
        match token.kind {
            TokenKind::Open(bracket) => open.push((bracket, token.position)),
            TokenKind::Close(_) => {
                open.pop();
            }
            _ => {}
        }
        here += 1;
    }
    let &(bracket, at) = open.last()?;
    let Some(token) = tokens.get(here) else {
        return Some(Unclosed::AtEnd {
            open: bracket,
            at,
            error_at: LastToken::Past,
        });
    };
    if token.position != position {
        return None;
    }
    match token.kind {
        TokenKind::Close(found) if found != closing(bracket) => Some(Unclosed::ClosedByAnother {
            open: bracket,
            at,
            found,
        }),
        // The last token (ron points at it when the text ends too soon): what it leaves open.
        _ if here + 1 == tokens.len() => {
            match token.kind {
                TokenKind::Open(bracket) => open.push((bracket, token.position)),
                TokenKind::Close(_) => {
                    open.pop();
                }
                _ => {}
            }
            let error_at = match token.kind {
                TokenKind::Open(_) | TokenKind::Close(_) | TokenKind::Comma => LastToken::Bracket,
                _ => LastToken::Value,
            };
            let &(open, at) = open.last()?;
            Some(Unclosed::AtEnd { open, at, error_at })
        }
        TokenKind::Open('(')
            if bracket == '('
                && open.len() >= 2
                && open[open.len() - 2].0 == '['
                && matches!(
                    tokens.get(here + 1).map(|t| &t.kind),
                    Some(TokenKind::Key(_))
                )
                && tokens.get(here + 2).map(|t| &t.kind) == Some(&TokenKind::Colon) =>
        {
            Some(Unclosed::EntryInStruct { at })
        }
        TokenKind::Key(_) if bracket == '[' => {
            let colon_follows = tokens.get(here + 1).map(|t| &t.kind) == Some(&TokenKind::Colon);
            // The token before: the comma after an entry, or an entry's closing bracket (the
            // comma left out too); not the list's own `[`.
            let after_an_entry = here > 0
                && matches!(
                    tokens[here - 1].kind,
                    TokenKind::Comma | TokenKind::Close(_)
                )
                && tokens[here - 1].position > at;
            (colon_follows && after_an_entry).then_some(Unclosed::FieldInList { at })
        }
        _ => None,
    }
}

/// The bracket that closes `open`.
pub(crate) fn closing(open: char) -> char {
    match open {
        '(' => ')',
        '[' => ']',
        _ => '}',
    }
}

/// The index of the first token of the value of top-level field `field`.
fn field_value_index(tokens: &[Token], field: &str) -> Option<usize> {
    let mut depth = 0usize;
    for (i, token) in tokens.iter().enumerate() {
        match &token.kind {
            TokenKind::Open(_) => depth += 1,
            TokenKind::Close(_) => depth = depth.saturating_sub(1),
            TokenKind::Key(name)
                if depth == 1
                    && name == field
                    && tokens.get(i + 1).map(|t| &t.kind) == Some(&TokenKind::Colon) =>
            {
                return (i + 2 < tokens.len()).then_some(i + 2);
            }
            _ => {}
        }
    }
    None
}

/// The index of the first token of the value of field `field` of the struct whose value
/// begins at token `value`: past a struct's or a variant's name and its brackets (`Some((`),
/// the fields at the first depth inside.
fn inner_field_value_index(tokens: &[Token], value: usize, field: &str) -> Option<usize> {
    let mut start = value;
    loop {
        match tokens.get(start).map(|t| &t.kind) {
            Some(TokenKind::Open(_)) => start += 1,
            Some(TokenKind::Key(_))
                if matches!(
                    tokens.get(start + 1).map(|t| &t.kind),
                    Some(TokenKind::Open(_))
                ) =>
            {
                start += 1;
            }
            _ => break,
        }
    }
    if start == value {
        // Not a struct: a number, a list's element, ...
        return None;
    }
    let mut depth = 0usize;
    for (i, token) in tokens.iter().enumerate().skip(start) {
        match &token.kind {
            TokenKind::Open(_) => depth += 1,
            TokenKind::Close(_) if depth == 0 => return None,
            TokenKind::Close(_) => depth -= 1,
            TokenKind::Key(name)
                if depth == 0
                    && name == field
                    && tokens.get(i + 1).map(|t| &t.kind) == Some(&TokenKind::Colon) =>
            {
                return (i + 2 < tokens.len()).then_some(i + 2);
            }
            _ => {}
        }
    }
    None
}

#[derive(Debug, PartialEq)]
enum TokenKind {
    Open(char),
    Close(char),
    Comma,
    Colon,
    /// An identifier or a string: something that can name a field.
    Key(String),
    /// Anything else: a number, a char literal, `#`, `!`, ...
    Other,
}

#[derive(Debug)]
struct Token {
    kind: TokenKind,
    position: TextPosition,
}

/// A cursor over the characters of the text that keeps the line and column.
struct Cursor<'a> {
    chars: std::iter::Peekable<std::str::Chars<'a>>,
    position: TextPosition,
}

impl Cursor<'_> {
    fn peek(&mut self) -> Option<char> {
        self.chars.peek().copied()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.chars.next()?;
        if c == '\n' {
            self.position.line += 1;
            self.position.column = 1;
        } else {
            self.position.column += 1;
        }
        Some(c)
    }

    /// Skips a string whose opening `"` has been consumed, honouring backslash escapes.
    /// Returns its content with escapes left as written, which is enough to compare keys.
    fn string(&mut self) -> String {
        let mut content = String::new();
        while let Some(c) = self.bump() {
            match c {
                '"' => break,
                '\\' => {
                    content.push(c);
                    if let Some(escaped) = self.bump() {
                        content.push(escaped);
                    }
                }
                _ => content.push(c),
            }
        }
        content
    }

    /// Skips a RON raw string `r#"..."#` after its `r`, with any number of hashes.
    fn raw_string(&mut self) {
        let mut hashes = 0usize;
        while self.peek() == Some('#') {
            self.bump();
            hashes += 1;
        }
        if self.bump() != Some('"') {
            return;
        }
        'content: while let Some(c) = self.bump() {
            if c != '"' {
                continue;
            }
            for _ in 0..hashes {
                if self.peek() != Some('#') {
                    continue 'content;
                }
                self.bump();
            }
            return;
        }
    }

    /// Skips a block comment after its `/*`; RON block comments nest. Whether it was closed
    /// before the end of the text.
    fn block_comment(&mut self) -> bool {
        let mut depth = 1usize;
        while let Some(c) = self.bump() {
            match (c, self.peek()) {
                ('*', Some('/')) => {
                    self.bump();
                    depth -= 1;
                    if depth == 0 {
                        return true;
                    }
                }
                ('/', Some('*')) => {
                    self.bump();
                    depth += 1;
                }
                _ => {}
            }
        }
        false
    }
}

pub(crate) fn is_identifier_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

fn tokenize(text: &str) -> Vec<Token> {
    tokenize_noting_comment(text).0
}

/// Where a block comment (`/*`) that the end of `text` leaves open begins, if one does: ron
/// then says only that the text ended, and a bracket before it was blamed.
pub(crate) fn unclosed_comment(text: &str) -> Option<TextPosition> {
    tokenize_noting_comment(text).1
}

/// The tokens of `text`, and where a block comment the end of it leaves open begins.
fn tokenize_noting_comment(text: &str) -> (Vec<Token>, Option<TextPosition>) {
    let mut unclosed = None;
    let mut cursor = Cursor {
        chars: text.chars().peekable(),
        position: TextPosition { line: 1, column: 1 },
    };
    let mut tokens = Vec::new();
    while let Some(c) = cursor.peek() {
        let position = cursor.position;
        let mut push = |kind| tokens.push(Token { kind, position });
        if c.is_whitespace() {
            cursor.bump();
            continue;
        }
        cursor.bump();
        match c {
            '(' | '[' | '{' => push(TokenKind::Open(c)),
            ')' | ']' | '}' => push(TokenKind::Close(c)),
            ',' => push(TokenKind::Comma),
            ':' => push(TokenKind::Colon),
            '"' => push(TokenKind::Key(cursor.string())),
            '\'' => {
                // A char literal such as 'a' or '\''.
                while let Some(c) = cursor.bump() {
                    match c {
                        '\\' => {
                            cursor.bump();
                        }
                        '\'' => break,
                        _ => {}
                    }
                }
                push(TokenKind::Other);
            }
            '/' if cursor.peek() == Some('/') => {
                while cursor.peek().is_some_and(|c| c != '\n') {
                    cursor.bump();
                }
            }
            '/' if cursor.peek() == Some('*') => {
                cursor.bump();
                if !cursor.block_comment() {
                    unclosed = Some(position);
                }
            }
            'r' if matches!(cursor.peek(), Some('#' | '"')) => {
                cursor.raw_string();
                push(TokenKind::Other);
            }
            'b' if cursor.peek() == Some('"') => {
                cursor.bump();
                cursor.string();
                push(TokenKind::Other);
            }
            c if is_identifier_char(c) => {
                let mut word = String::from(c);
                while let Some(next) = cursor.peek().filter(|&c| is_identifier_char(c)) {
                    word.push(next);
                    cursor.bump();
                }
                push(TokenKind::Key(word));
            }
            _ => push(TokenKind::Other),
        }
    }
    (tokens, unclosed)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `text` marks the expected element starts with `$`; checks that element `k` of `field`
    /// is found at the k-th mark and that there are no more elements.
    fn check(text: &str, field: &str) {
        let mut marks = Vec::new();
        let mut clean = String::new();
        let mut position = TextPosition { line: 1, column: 1 };
        for c in text.chars() {
            if c == '$' {
                marks.push(position);
                continue;
            }
            clean.push(c);
            if c == '\n' {
                position.line += 1;
                position.column = 1;
            } else {
                position.column += 1;
            }
        }
        for (k, &mark) in marks.iter().enumerate() {
            assert_eq!(
                TextPosition::of_element(&clean, field, k),
                Some(mark),
                "element {k} in {clean}"
            );
        }
        assert_eq!(TextPosition::of_element(&clean, field, marks.len()), None);
        // The index of many lookups finds the same, in any order, the field too.
        let mut index = TextIndex::new(&clean);
        for k in (0..=marks.len()).rev() {
            assert_eq!(index.element(field, k), marks.get(k).copied(), "{clean}");
        }
        assert_eq!(
            index.field(field),
            TextPosition::of_field(&clean, field),
            "{clean}"
        );
    }

    #[test]
    fn ron_lists() {
        check("(vehicles: [$(id: 1), $(id: 2)])", "vehicles");
        check("(vehicles: [$(id: 1), $(id: 2),])", "vehicles");
        check("(vehicles: [])", "vehicles");
        check("(vehicles: [\n  $(id: 1),\n  $(id: 2),\n])", "vehicles");
        check(
            "Scenario(targets: [1], vehicles: [$(a: [1, 2]), $3])",
            "vehicles",
        );
        check(
            "#![enable(implicit_some)]\n(vehicles: [$(id: 1)])",
            "vehicles",
        );
    }

    #[test]
    fn nested_fields_of_the_same_name_are_not_top_level() {
        check("(a: (vehicles: [1, 2]), vehicles: [$3])", "vehicles");
        check(
            "(events: [$(time: 1.0, event: PopUpObstacle((id: 1, vertices: [(0.0, 0.0)])))])",
            "events",
        );
    }

    #[test]
    fn strings_and_comments_are_skipped() {
        check(
            "(name: \"vehicles: [x, y]\", vehicles: [$(id: 1) /* , (id: 9) */, $2])",
            "vehicles",
        );
        check(
            "(vehicles: [ // a comment, with a comma\n $1, /* a /* nested */ one, */ $2])",
            "vehicles",
        );
        check(
            "(name: r#\"a \"raw\" ], string\"#, vehicles: [$1])",
            "vehicles",
        );
        check(
            "(name: \"a \\\" quote ]\", vehicles: [$'\\'', $'a'])",
            "vehicles",
        );
        check("(name: \"ünïcödé\", vehicles: [$1])", "vehicles");
    }

    #[test]
    fn json_lists() {
        check(
            "{\"name\": \"x\", \"vehicles\": [${\"id\": 1}, ${\"id\": 2} ]}",
            "vehicles",
        );
        check("{\"vehicles\": [\n  $[1, 2],\n  $[3, 4]\n]}", "vehicles");
    }

    #[test]
    fn fields() {
        let text = "(\n  name: \"x\",\n  world: (min: (0.0, 0.0), max: (1.0, 1.0)),\n)";
        assert_eq!(
            TextPosition::of_field(text, "world"),
            Some(TextPosition {
                line: 3,
                column: 10
            })
        );
        assert_eq!(TextPosition::of_field(text, "min"), None);
        assert_eq!(TextPosition::of_field(text, "vehicles"), None);
        assert_eq!(TextPosition::of_element(text, "name", 0), None);
    }

    /// The position of the first `$` in `text`, and the text without it.
    fn marked(text: &str) -> (TextPosition, String) {
        let offset = text.find('$').expect("a mark");
        (position_of(text, offset), text.replacen('$', "", 1))
    }

    #[test]
    fn unclosed_brackets() {
        let open_at = |text: &str| {
            let (at, clean) = marked(text);
            unclosed_bracket(&clean, at)
        };
        let at = |line, column| TextPosition { line, column };
        let another = |open, at, found| Some(Unclosed::ClosedByAnother { open, at, found });
        assert_eq!(open_at("(a: [1, 2$)"), another('[', at(1, 5), ')'));
        assert_eq!(open_at("(a: [(x: 1$])"), another('(', at(1, 6), ']'));
        assert_eq!(
            open_at("(a: [\"])\", /* ) */ $)"),
            another('[', at(1, 5), ')')
        );
        // A field name after a finished entry of a list, with or without its comma.
        let field = |at| Some(Unclosed::FieldInList { at });
        assert_eq!(open_at("(a: [(x: 1),\n $y: 2])"), field(at(1, 5)));
        assert_eq!(open_at("(a: [(x: 1)\n $y: 2])"), field(at(1, 5)));
        // A struct's next entry in a list where its own next field goes, with or without
        // the comma after the last field; not a struct that is no list's entry, nor a
        // bracket that begins no struct.
        let entry = |at| Some(Unclosed::EntryInStruct { at });
        assert_eq!(open_at("[(x: 1,\n $(x: 2)]"), entry(at(1, 2)));
        assert_eq!(open_at("[(x: 1\n $(x: 2)]"), entry(at(1, 2)));
        assert_eq!(open_at("(a: (x: 1, $(x: 2)))"), None);
        assert_eq!(open_at("[(x: 1, $(2.0, 3.0))]"), None);
        // The end of the text with brackets open: the innermost.
        let end = |open, at| {
            Some(Unclosed::AtEnd {
                open,
                at,
                error_at: LastToken::Past,
            })
        };
        let last = |open, at, error_at| Some(Unclosed::AtEnd { open, at, error_at });
        assert_eq!(open_at("(a: [1, 2] $"), end('(', at(1, 1)));
        assert_eq!(
            open_at("(a: [(x: 1),\n  // a comment\n$"),
            end('[', at(1, 5))
        );
        assert_eq!(open_at("(a: [1, 2]$"), end('(', at(1, 1)));
        // ron points at the last token when the text ends too soon.
        assert_eq!(
            open_at("(a: [1, 2$]"),
            last('(', at(1, 1), LastToken::Bracket)
        );
        assert_eq!(open_at("(a: [1, $2"), last('[', at(1, 5), LastToken::Value));
        assert_eq!(open_at("(a: [1, 2$])"), None);
        // A bracket that closes what is open, a field name inside a struct or first in a
        // list (a struct written without its brackets), a value.
        assert_eq!(open_at("(a: [1, 2]$)"), None);
        assert_eq!(open_at("(a: (x: 1, $y: 2)"), None);
        assert_eq!(open_at("(a: [$x: 1])"), None);
        assert_eq!(open_at("(a: [1, $x])"), None);
    }

    #[test]
    fn blanks_are_skipped_up_to_the_end() {
        let skip = |text: &str, end: TextPosition| {
            let (start, clean) = marked(text);
            skip_blanks(&clean, start, end)
        };
        let at = |line, column| TextPosition { line, column };
        assert_eq!(skip("(a:$  /* c /* d */ */ // e\n  3)", at(9, 9)), at(2, 3));
        assert_eq!(skip("(a:$   3)", at(1, 6)), at(1, 6));
        assert_eq!(skip("(a: $-3)", at(1, 7)), at(1, 5));
    }

    /// `text` marks the expected start of the value at `path` with `$` (none: not found).
    fn check_path(text: &str, path: &[&str]) {
        let expected = text.find('$').map(|offset| {
            let before = &text[..offset];
            TextPosition {
                line: before.matches('\n').count() + 1,
                column: before.rsplit('\n').next().unwrap_or("").chars().count() + 1,
            }
        });
        let clean = text.replace('$', "");
        assert_eq!(
            TextPosition::of_path(&clean, path),
            expected,
            "{path:?} in {clean}"
        );
    }

    #[test]
    fn nested_fields() {
        let ron = "(\n  steps: 5,\n  parameters: (\n    max_turn: $10.0,\n  ),\n)";
        check_path(ron, &["parameters", "max_turn"]);
        check_path("(\n  parameters: $(max_turn: 1.0),\n)", &["parameters"]);
        check_path(
            "(parameters: (max_turn: 1.0), max_turn: $2.0)",
            &["max_turn"],
        );
        check_path(
            "(parameters: (a: (max_turn: 1.0), max_turn: $2.0))",
            &["parameters", "max_turn"],
        );
        check_path("(parameters: (headings: 3))", &["parameters", "max_turn"]);
        check_path(
            "(parameters: 3, max_turn: 1.0)",
            &["parameters", "max_turn"],
        );
        check_path("(steps: 3)", &["parameters", "max_turn"]);
        check_path("(parameters: (max_turn: 1.0))", &[]);
        // Through a struct's name and Some(...), with implicit_some or without.
        check_path(
            "(parameters: SearchParameters(tracking: Some((range: $-1.0))))",
            &["parameters", "tracking", "range"],
        );
        check_path(
            "(parameters: (tracking: (shrink: 2.0, range: $-1.0)))",
            &["parameters", "tracking", "range"],
        );
        check_path(
            "(parameters: (spreading: (rate: 0.1), rate: $0.2))",
            &["parameters", "rate"],
        );
        check_path(
            "{\"parameters\": {\"tracking\": {\"range\": $-1}}}",
            &["parameters", "tracking", "range"],
        );
        check_path(
            "{\"parameters\": {\"weights\": $[1, 2]}, \"x\": {\"weights\": 3}}",
            &["parameters", "weights"],
        );
    }
}
