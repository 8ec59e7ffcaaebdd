//! The lecture's notation from the ASCII that decks, scenes and labels are typed in: every
//! text a figure draws passes through [`notation`], so that `xi`, `lambda`, `P^-1`, `x^2`,
//! `sqrt(xi1)`, `+-`, `<=`, `1e-9` reach a slide as ξ, λ, P⁻¹, x², √ξ₁, ±, ≤, 10⁻⁹; and a
//! method's label reaches a legend in the lecture's words ([`legend`]): `p(x) = 2x`, not
//! `importance(linear(a=0, b=1)), independent`.

/// Literal rewrites, longest first where one starts another.
const LITERALS: [(&str, &str); 19] = [
    ("N^-1/2", "1/√N"),
    ("N^-1.5", "1/(N√N)"),
    ("N^-1", "1/N"),
    ("N^-2", "1/N²"),
    ("+-", "±"),
    ("<=", "≤"),
    (">=", "≥"),
    (" - ", " − "),
    ("(-", "(−"),
    ("= -", "= −"),
    ("by -", "by −"),
    ("L_i(w)", "Lᵢ(ω)"),
    ("p(w)", "p(ω)"),
    ("/N sum ", "/N Σ "),
    ("sum_i", "Σᵢ"),
    ("proportional to ", "∝ "),
    ("dw", "dω"),
    ("directions w", "directions ω"),
    ("-inf", "−∞"),
];

/// Words drawn as symbols.
const WORDS: [(&str, &str); 9] = [
    ("xi", "ξ"),
    ("xi1", "ξ₁"),
    ("xi2", "ξ₂"),
    ("xi3", "ξ₃"),
    ("lambda", "λ"),
    ("theta", "θ"),
    ("phi", "φ"),
    ("pi", "π"),
    ("sobol", "Sobol"),
];

const SUPERSCRIPTS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

fn is_word(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// `text` in the lecture's notation.
pub fn notation(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len() + 8);
    let mut i = 0;
    let at_word_start = |i: usize| i == 0 || !is_word(chars[i - 1]);
    // Whether `from` is written at `at`.
    let starts = |at: usize, from: &str| from.chars().enumerate().all(|(n, c)| chars.get(at + n) == Some(&c));
    'scan: while i < chars.len() {
        for (from, to) in LITERALS {
            // A rewrite that starts or ends in a letter stands alone: "dw", not "dwell".
            let first = from.chars().next().is_some_and(is_word);
            let last = from.chars().last().is_some_and(is_word);
            let n = from.chars().count();
            if starts(i, from)
                && (!first || at_word_start(i))
                && (!last || chars.get(i + n).is_none_or(|c| !is_word(*c)))
            {
                out.push_str(to);
                i += n;
                continue 'scan;
            }
        }
        let c = chars[i];
        // x^2, 2^-24, P^-1: a whole exponent in superscript (not e^(...) or 2^1.5).
        if c == '^' {
            let mut j = i + 1;
            if chars.get(j) == Some(&'-') {
                j += 1;
            }
            let digits = chars[j..].iter().take_while(|c| c.is_ascii_digit()).count();
            let next = chars.get(j + digits);
            if digits > 0 && !matches!(next, Some('.') | Some('/')) {
                if j > i + 1 {
                    out.push('⁻');
                }
                for d in &chars[j..j + digits] {
                    out.push(SUPERSCRIPTS[d.to_digit(10).unwrap_or(0) as usize]);
                }
                i = j + digits;
                continue;
            }
        }
        // -log and -ln at a term's start: a minus sign.
        if c == '-' && at_word_start(i) && (starts(i + 1, "log") || starts(i + 1, "ln")) {
            out.push('−');
            i += 1;
            continue;
        }
        if at_word_start(i) && c.is_ascii_alphanumeric() {
            let end = i + chars[i..].iter().take_while(|c| is_word(**c)).count();
            let word: String = chars[i..end].iter().collect();
            if let Some((_, symbol)) = WORDS.iter().find(|(w, _)| *w == word) {
                out.push_str(symbol);
                i = end;
                continue;
            }
            // 1e-9, 2e6 (a number in scientific notation): 10⁻⁹, 2·10⁶.
            if let Some(power) = scientific(&word, chars.get(end).copied(), &chars[end..]) {
                out.push_str(&power.0);
                i = end + power.1;
                continue;
            }
            // X_i: a subscript i.
            if let Some(stem) = word.strip_suffix("_i")
                && !stem.is_empty()
                && !stem.contains('_')
            {
                out.push_str(&notation(stem));
                out.push('ᵢ');
                i = end;
                continue;
            }
            // sqrt(xi1): a root of one term drops its brackets.
            if word == "sqrt" && chars.get(end) == Some(&'(') {
                let close = chars[end..].iter().position(|c| *c == ')').map(|p| end + p);
                match close {
                    Some(close) if chars[end + 1..close].iter().all(|c| is_word(*c)) && close > end + 1 => {
                        let inner: String = chars[end + 1..close].iter().collect();
                        out.push('√');
                        out.push_str(&notation(&inner));
                        i = close + 1;
                    }
                    _ => {
                        out.push('√');
                        i = end;
                    }
                }
                continue;
            }
            out.push_str(&word);
            i = end;
            continue;
        }
        out.push(c);
        i += 1;
    }
    out
}

/// A number like `1e-9` (its digits `word`, then `-9` after it when the exponent is
/// negative) as a power of ten, and how many characters past `word` it took.
fn scientific(word: &str, next: Option<char>, after: &[char]) -> Option<(String, usize)> {
    let (mantissa, exponent) = word.split_once('e')?;
    if mantissa.is_empty() || !mantissa.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    let (negative, digits, taken) = if exponent.is_empty() && next == Some('-') {
        let digits: String = after[1..].iter().take_while(|c| c.is_ascii_digit()).collect();
        (true, digits.clone(), 1 + digits.len())
    } else {
        (false, exponent.to_string(), 0)
    };
    if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    if after.get(taken).is_some_and(|c| is_word(*c) || *c == '.') {
        return None;
    }
    let mut power = String::from("10");
    if negative {
        power.push('⁻');
    }
    for d in digits.chars() {
        power.push(SUPERSCRIPTS[d.to_digit(10)? as usize]);
    }
    let text = if mantissa == "1" { power } else { format!("{mantissa}·{power}") };
    Some((text, taken))
}

/// A method's label (`Method::label`, which the command line and JSON speak) as a legend
/// names it in the lecture's words: `uniform, independent` is "uniform",
/// `importance(linear(a=0, b=1)), sobol` is "p(x) = 2x, Sobol". Other labels pass through
/// [`notation`].
pub fn legend(label: &str) -> String {
    let sampler = |s: &str| match s {
        "independent" => String::new(),
        "sobol" => ", Sobol".into(),
        "halton" => ", Halton".into(),
        other => format!(", {other}"),
    };
    let pdf = |p: &str| match p {
        "linear(a=0, b=1)" => "p(x) = 2x".to_string(),
        "cosine" => "p(x) = cos x".to_string(),
        "cosine-hemisphere" => "p(ω) = cos θ / π".to_string(),
        "table" => "p ∝ f (a table)".to_string(),
        other => match (linear_range(other), typed_density(other)) {
            (Some((a, b)), _) => format!("p(x) ∝ x on [{a}, {b}]"),
            (_, Some(f)) => format!("p ∝ {f}"),
            _ => format!("p = {}", notation(other)),
        },
    };
    // A label with a measurement after it ("uniform, independent: misses").
    if let Some((head, tail)) = label.split_once(": ")
        && (head.starts_with("uniform, ") || head.starts_with("importance("))
    {
        return format!("{}: {}", legend(head), notation(tail));
    }
    if let Some(s) = label.strip_prefix("uniform, ") {
        return match s {
            "independent" => "uniform".into(),
            "sobol" => "Sobol".into(),
            "halton" => "Halton".into(),
            other => other.to_string(),
        };
    }
    if let Some(rest) = label.strip_prefix("importance(")
        && let Some((p, s)) = rest.rsplit_once("), ")
    {
        return format!("{}{}", pdf(p), sampler(s));
    }
    if let Some(rest) = label.strip_prefix("naive Vol(D) mean f, X from ")
        && let Some((p, s)) = rest.rsplit_once(", ")
    {
        return format!("Vol(D)/N Σ f(Xᵢ), X from {}{}", pdf(p), sampler(s));
    }
    notation(label)
}

/// The density of `typed(EXPR on [A, B])` as the lecture writes it: 1 + 3·x.
fn typed_density(label: &str) -> Option<String> {
    let inner = label.strip_prefix("typed(")?.strip_suffix(')')?;
    let (expr, _) = inner.rsplit_once(" on [")?;
    let mut out = String::new();
    // f · f is f².
    let expr = match expr.split_once(" * ") {
        Some((a, b)) if a == b && !a.contains(' ') => format!("{a}^2"),
        _ => expr.to_string(),
    };
    let chars: Vec<char> = expr.replace(" * ", "·").chars().collect();
    for (i, c) in chars.iter().enumerate() {
        // 1.0 is 1: a ".0" ending a number goes.
        let ends_number = i >= 1 && chars[i - 1].is_ascii_digit() && chars.get(i + 1) == Some(&'0');
        let then = chars.get(i + 2).is_none_or(|c| !c.is_ascii_digit());
        if *c == '.' && ends_number && then {
            continue;
        }
        if *c == '0'
            && i >= 2
            && chars[i - 1] == '.'
            && chars[i - 2].is_ascii_digit()
            && then_at(&chars, i + 1)
        {
            continue;
        }
        out.push(*c);
    }
    Some(notation(&out))
}

fn then_at(chars: &[char], i: usize) -> bool {
    chars.get(i).is_none_or(|c| !c.is_ascii_digit())
}

/// The range of `linear(a=A, b=B)`, each end as the lecture writes it (π for 3.14159265).
fn linear_range(label: &str) -> Option<(String, String)> {
    let inner = label.strip_prefix("linear(a=")?.strip_suffix(')')?;
    let (a, b) = inner.split_once(", b=")?;
    let end = |v: &str| -> Option<String> {
        let x: f64 = v.parse().ok()?;
        Some(if (x - std::f64::consts::PI).abs() < 1e-6 { "π".to_string() } else { v.to_string() })
    };
    Some((end(a)?, end(b)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lectures_ascii_is_drawn_in_its_notation() {
        let cases = [
            ("X = -log(1 - xi) / lambda", "X = −log(1 − ξ) / λ"),
            ("P^-1(xi) = 2 sqrt(3 xi + 1)", "P⁻¹(ξ) = 2 √(3 ξ + 1)"),
            ("Y = sqrt(xi2), p = cos(theta)/pi", "Y = √ξ₂, p = cos(θ)/π"),
            ("x^2 + y^2 <= 1, 2^18 points, 2^-24", "x² + y² ≤ 1, 2¹⁸ points, 2⁻²⁴"),
            ("+-0.01 at N = 1e6, a floor near 1e-9", "±0.01 at N = 10⁶, a floor near 10⁻⁹"),
            ("converges like N^-1/2, N^-1.5, N^-2", "converges like 1/√N, 1/(N√N), 1/N²"),
            ("Vol(D)/N sum f(X_i); E = integral of L_i(w) dw", "Vol(D)/N Σ f(Xᵢ); E = integral of Lᵢ(ω) dω"),
            ("p proportional to f", "p ∝ f"),
            // Words that hold the letters stay words.
            (
                "pixels, axis, a pipeline, x-axis, e^(-x), 2^1.5, F_N",
                "pixels, axis, a pipeline, x-axis, e^(−x), 2^1.5, F_N",
            ),
            ("cosine-weighted, 1e3x, 2e-1", "cosine-weighted, 1e3x, 2·10⁻¹"),
            (
                "random directions w, from -inf to x, sobol 400/400",
                "random directions ω, from −∞ to x, Sobol 400/400",
            ),
        ];
        for (ascii, drawn) in cases {
            assert_eq!(notation(ascii), drawn, "{ascii}");
        }
    }

    #[test]
    fn a_methods_label_reaches_a_legend_in_the_lectures_words() {
        let cases = [
            ("uniform, independent", "uniform"),
            ("uniform, stratified", "stratified"),
            ("uniform, sobol", "Sobol"),
            ("importance(linear(a=0, b=1)), independent", "p(x) = 2x"),
            ("importance(cosine-hemisphere), sobol", "p(ω) = cos θ / π, Sobol"),
            (
                "naive Vol(D) mean f, X from linear(a=0, b=1), independent",
                "Vol(D)/N Σ f(Xᵢ), X from p(x) = 2x",
            ),
            ("uniform, independent: misses", "uniform: misses"),
            ("importance(linear(a=0, b=3.14159265)), independent", "p(x) ∝ x on [0, π]"),
            ("4. warp each canonical xi_i", "4. warp each canonical ξᵢ"),
            ("importance(typed(1.0 + 3.0 * x on [0, 1])), independent", "p ∝ 1 + 3·x"),
            ("importance(typed(sin(x) * sin(x) on [0, 3.14159265])), sobol", "p ∝ sin(x)², Sobol"),
            ("importance(typed(2.05 * x on [0, 1])), independent", "p ∝ 2.05·x"),
            ("midpoint", "midpoint"),
            ("N^-1/2", "1/√N"),
        ];
        for (label, name) in cases {
            assert_eq!(legend(label), name, "{label}");
        }
    }
}
