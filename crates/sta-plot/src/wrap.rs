//! Titles too long for one line, broken where a reader expects it: after the commas and
//! semicolons that separate a title's items (`l = (8, 3) m, d = 2 m, tf = 6 s`; not those
//! inside brackets), so that an item such as `d = 2 m` is never split from its unit; an item
//! wider than a line alone is broken at its spaces. Used by the charts' overall title and the animation frames' titles.

/// The lines of `text`, each as wide as `fits` allows where possible.
pub(crate) fn wrap(text: &str, fits: impl Fn(&str) -> bool) -> Vec<String> {
    // the items, each with the separator that ends it
    let mut items: Vec<String> = vec![String::new()];
    let mut depth = 0i32;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            _ => {}
        }
        let last = items.last_mut().expect("an item");
        last.push(c);
        if matches!(c, ',' | ';') && depth <= 0 && chars.peek() == Some(&' ') {
            chars.next();
            items.push(String::new());
        }
    }
    let mut lines: Vec<String> = Vec::new();
    for item in items {
        let joined = lines.last().map(|l| format!("{l} {item}"));
        match joined {
            Some(j) if fits(&j) => *lines.last_mut().expect("a line") = j,
            _ if fits(&item) => lines.push(item),
            // an item wider than a line: at its spaces
            _ => {
                for word in item.split(' ') {
                    let joined = lines.last().map(|l| format!("{l} {word}"));
                    match joined {
                        Some(j) if fits(&j) => *lines.last_mut().expect("a line") = j,
                        _ => lines.push(word.to_string()),
                    }
                }
            }
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn breaks_after_items_and_keeps_each_whole() {
        let fits = |s: &str| s.chars().count() <= 30;
        let lines = wrap("hanging double, l = (8, 3) m, d = 2 m, tf = 6 s", fits);
        assert_eq!(
            lines,
            ["hanging double, l = (8, 3) m,", "d = 2 m, tf = 6 s"]
        );
        assert!(lines.iter().all(|l| fits(l)));
        // an item longer than a line goes at its spaces
        let lines = wrap("a very long item without any comma at all in it", fits);
        assert!(
            lines.len() == 2 && lines.iter().all(|l| fits(l)),
            "{lines:?}"
        );
        assert_eq!(wrap("short", fits), ["short"]);
    }
}
