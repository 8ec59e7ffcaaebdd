//! A WGSL function typed by a user, checked by naga before anything reaches the GPU: it must
//! parse, validate, define `fn NAME(x: f32) -> f32`, declare no bindings or entry points,
//! and not reuse a name the shader library defines. Errors carry the line and column in the
//! user's own text.
//!
//! Loops are bounded: every loop body in the snippet starts with a call that counts
//! iterations per evaluation, and breaks out once [`LOOP_GUARD_LIMIT`] is passed; the
//! evaluation is then reported as not terminating (the GPU never runs unbounded work).

use std::fmt;
use std::sync::OnceLock;

/// Total loop iterations one evaluation of a snippet may take (all loops together). Kept
/// below llvmpipe's own cap of 65535 iterations a loop, which ends longer loops silently.
pub const LOOP_GUARD_LIMIT: u32 = 1 << 15;
/// Longest snippet accepted, in bytes.
pub const MAX_SNIPPET_BYTES: usize = 16 * 1024;

/// The role a snippet plays, which fixes the function it must define.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A density (or any f >= 0) to normalise and sample: `fn f(x: f32) -> f32`.
    Density,
    /// An integrand: `fn f(x: f32) -> f32`.
    Integrand,
    /// A hand-derived inverse CDF: `fn inv(u: f32) -> f32`.
    Inverse,
}

impl Role {
    pub fn function(self) -> &'static str {
        match self {
            Role::Density | Role::Integrand => "f",
            Role::Inverse => "inv",
        }
    }

    fn signature(self) -> String {
        let arg = if self == Role::Inverse { "u" } else { "x" };
        format!("fn {}({arg}: f32) -> f32", self.function())
    }
}

/// Where in the user's text an error points (1-based line and column, byte span).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub line: u32,
    pub column: u32,
    pub offset: usize,
    pub length: usize,
}

/// A snippet that failed to check: naga's message, where, and the rendered report with the
/// offending line and a caret under the span.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SnippetError {
    pub role: Role,
    /// The text that was checked.
    pub source_text: String,
    pub message: String,
    pub location: Option<Location>,
    pub report: String,
}

impl fmt::Display for SnippetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self.role.function();
        match &self.location {
            Some(l) => write!(f, "in `{name}` at line {}, column {}: {}", l.line, l.column, self.message)?,
            None => write!(f, "in `{name}`: {}", self.message)?,
        }
        if !self.report.is_empty() {
            write!(f, "\n{}", self.report.trim_end())?;
        }
        Ok(())
    }
}

impl std::error::Error for SnippetError {}

/// A checked snippet: the user's text and the loop-guarded text spliced into kernels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Snippet {
    pub role: Role,
    pub source: String,
    guarded: String,
    /// The built-in sines and cosines the kernel replaces with trig.wgsl's.
    shadowed: Vec<&'static str>,
}

impl Snippet {
    /// Checks `source` for `role`.
    ///
    /// ```
    /// use warpscope::snippet::{Role, Snippet};
    /// assert!(Snippet::new(Role::Density, "fn f(x: f32) -> f32 { return exp(-x * x); }").is_ok());
    /// let err = Snippet::new(Role::Density, "fn f(x: f32) -> f32 { return y; }").unwrap_err();
    /// assert_eq!(err.location.unwrap().column, 30);
    /// assert!(err.message.contains("`y`"));
    /// ```
    pub fn new(role: Role, source: &str) -> Result<Snippet, SnippetError> {
        let error = |message: String, span: Option<naga::Span>| {
            let location = span.filter(|s| s.is_defined()).map(|s| location(source, s));
            let report = location.as_ref().map(|l| caret_report(source, l)).unwrap_or_default();
            SnippetError { role, source_text: source.to_string(), message, location, report }
        };
        // An error that names no place in the text is placed where the snippet's function
        // is (or its text begins): every error about a snippet says a line and a column.
        let placed = |mut e: SnippetError| {
            if e.location.is_none() {
                let l = location(source, whole_function_span(source, role.function()));
                e.report = caret_report(source, &l);
                e.location = Some(l);
            }
            e
        };
        if source.len() > MAX_SNIPPET_BYTES {
            return Err(error(
                format!("is {} bytes; snippets are limited to {MAX_SNIPPET_BYTES}", source.len()),
                None,
            ));
        }
        if source.trim().is_empty() {
            return Err(error(format!("is empty; write `{} {{ ... }}`", role.signature()), None));
        }
        // naga's own report: its message, where, and the line with carets.
        let naga_error = |message: String, at: Option<naga::SourceLocation>, report: String| SnippetError {
            role,
            source_text: source.to_string(),
            message,
            location: at.map(|l| Location {
                line: l.line_number,
                column: l.line_position,
                offset: l.offset as usize,
                length: l.length as usize,
            }),
            report,
        };
        let module = naga::front::wgsl::parse_str(source).map_err(|e| {
            placed(naga_error(
                e.message().to_string(),
                e.location(source),
                e.emit_to_string_with_path(source, role.function()),
            ))
        })?;
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .map_err(|e| {
            let mut message = e.as_inner().to_string();
            let mut cause: Option<&dyn std::error::Error> = std::error::Error::source(e.as_inner());
            while let Some(c) = cause {
                message = format!("{message}: {c}");
                cause = c.source();
            }
            placed(naga_error(
                message,
                e.location(source),
                e.emit_to_string_with_path(source, role.function()),
            ))
        })?;
        let shape = |(message, span): ShapeError| placed(error(message, span));
        check_shape(role, source, &module).map_err(shape)?;
        check_statements(&module).map_err(shape)?;
        check_integer_constants(source, &module).map_err(shape)?;
        let guarded = guard_loops(source, &module);
        let shadowed = shadowed_trig(source, &module, &info);
        Ok(Snippet { role, source: source.to_string(), guarded, shadowed })
    }

    /// Whether the snippet has loops (each guarded).
    pub fn has_loops(&self) -> bool {
        self.guarded.contains("if ws_guard_tripped() { break; }")
    }

    /// WGSL to splice into a kernel that imports trig.wgsl: the guard, the user's functions
    /// with guarded loops, the sin and cos they call as trig.wgsl's, and
    /// `fn <wrapper>(x: f32) -> vec2<f32>` returning (value, 1 if the guard tripped).
    pub fn wgsl(&self, wrapper: &str) -> String {
        let name = self.role.function();
        let shadows: String = self
            .shadowed
            .iter()
            .map(|f| {
                let part = if *f == "sin" { "y" } else { "x" };
                format!("fn {f}(x: f32) -> f32 {{\n    return sincos(x).{part};\n}}\n")
            })
            .collect();
        format!(
            "// ---- typed by the user ({name}), loops guarded ----\n\
             var<private> ws_guard: u32;\n\
             fn ws_guard_tripped() -> bool {{\n    ws_guard += 1u;\n    return ws_guard > {LOOP_GUARD_LIMIT}u;\n}}\n\
             {}\n{shadows}\
             fn {wrapper}(x: f32) -> vec2<f32> {{\n    ws_guard = 0u;\n    let y = {name}(x);\n    \
             return vec2<f32>(y, select(0.0, 1.0, ws_guard > {LOOP_GUARD_LIMIT}u));\n}}\n",
            self.guarded
        )
    }
}

fn location(source: &str, span: naga::Span) -> Location {
    let l = span.location(source);
    Location {
        line: l.line_number,
        column: l.line_position,
        offset: l.offset as usize,
        length: l.length as usize,
    }
}

/// Where `fn NAME` is written in `source`, else where its first word is: the place of an
/// error about the snippet as a whole.
fn whole_function_span(source: &str, name: &str) -> naga::Span {
    let defined = source.match_indices("fn ").find(|(at, _)| {
        source[at + 3..]
            .trim_start()
            .strip_prefix(name)
            .is_some_and(|rest| !rest.starts_with(|c: char| c.is_alphanumeric() || c == '_'))
    });
    match defined {
        Some((at, _)) => naga::Span::new(at as u32, (at + 3 + name.len()) as u32),
        None => text_span(source, source.trim_start()),
    }
}

/// The span of the first word of `text`, a suffix of `source`.
fn text_span(source: &str, text: &str) -> naga::Span {
    let at = source.len() - text.len();
    let word = text.find(char::is_whitespace).unwrap_or(text.len()).max(1).min(text.len());
    naga::Span::new(at as u32, (at + word) as u32)
}

/// The offending line with a caret under the span, as naga renders its own errors.
fn caret_report(source: &str, l: &Location) -> String {
    let line = source.lines().nth(l.line as usize - 1).unwrap_or_default();
    let width = l.length.clamp(1, line.len().saturating_sub(l.column as usize - 1).max(1));
    format!("{:>4} | {line}\n     | {}{}", l.line, " ".repeat(l.column as usize - 1), "^".repeat(width))
}

/// Names the shader library defines at global scope, which a snippet may not reuse.
fn reserved_names() -> &'static Vec<String> {
    static NAMES: OnceLock<Vec<String>> = OnceLock::new();
    NAMES.get_or_init(crate::shaders::global_names)
}

type ShapeError = (String, Option<naga::Span>);

/// Bytes of private and function-local variables a snippet may declare in all: every GPU
/// invocation holds its own copy (lavapipe grows past 6 GiB for one array of 2^24 floats).
pub const MAX_VARIABLE_BYTES: u64 = 16 * 1024;

/// Refuses variables whose storage, per invocation, would exhaust the device.
fn check_variable_sizes(module: &naga::Module) -> Result<(), ShapeError> {
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).map_err(|e| (format!("a type has no size: {e}"), None))?;
    let mut total = 0u64;
    let mut check = |name: Option<&str>, ty: naga::Handle<naga::Type>, span: naga::Span| {
        let size = layouter[ty].size as u64;
        total += size;
        if total > MAX_VARIABLE_BYTES {
            Err((
                format!(
                    "the variable `{}` takes {size} bytes, and the snippet's variables {total} in all: at most {MAX_VARIABLE_BYTES} bytes, since every GPU invocation holds its own",
                    name.unwrap_or("?")
                ),
                Some(span),
            ))
        } else {
            Ok(())
        }
    };
    for (handle, global) in module.global_variables.iter() {
        check(global.name.as_deref(), global.ty, module.global_variables.get_span(handle))?;
    }
    for (_, function) in module.functions.iter() {
        for (handle, local) in function.local_variables.iter() {
            check(local.name.as_deref(), local.ty, function.local_variables.get_span(handle))?;
        }
    }
    Ok(())
}

/// The function the role needs, with the right signature, and nothing a kernel would clash with.
fn check_shape(role: Role, source: &str, module: &naga::Module) -> Result<(), ShapeError> {
    if let Some(entry) = module.entry_points.first() {
        return Err((
            format!("declares the entry point `{}`; a snippet defines functions only", entry.name),
            Some(whole_function_span(source, &entry.name)),
        ));
    }
    for (handle, global) in module.global_variables.iter() {
        let span = Some(module.global_variables.get_span(handle));
        if global.binding.is_some() || global.space != naga::AddressSpace::Private {
            return Err((
                format!(
                    "declares the global `{}` in {:?} space; only private variables and constants are allowed",
                    global.name.as_deref().unwrap_or("?"),
                    global.space
                ),
                span,
            ));
        }
    }
    check_variable_sizes(module)?;
    let reserved = reserved_names();
    let named = module
        .functions
        .iter()
        .map(|(h, f)| (f.name.clone(), module.functions.get_span(h)))
        .chain(
            module
                .global_variables
                .iter()
                .map(|(h, g)| (g.name.clone(), module.global_variables.get_span(h))),
        )
        .chain(module.constants.iter().map(|(h, c)| (c.name.clone(), module.constants.get_span(h))))
        .chain(module.types.iter().map(|(h, t)| (t.name.clone(), module.types.get_span(h))));
    for (name, span) in named {
        if let Some(name) = name
            && reserved.binary_search(&name).is_ok()
        {
            return Err((
                format!("`{name}` is already defined by warpscope's shaders; give it another name"),
                Some(span),
            ));
        }
    }
    let wanted = role.function();
    let Some((handle, function)) = module.functions.iter().find(|(_, f)| f.name.as_deref() == Some(wanted))
    else {
        let defined: Vec<String> = module.functions.iter().filter_map(|(_, f)| f.name.clone()).collect();
        let found = if defined.is_empty() {
            "no function".to_string()
        } else {
            format!("only {}", defined.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", "))
        };
        // Placed at the first function defined, the one that is not the role's.
        let first = module.functions.iter().next().map(|(h, _)| module.functions.get_span(h));
        return Err((format!("defines {found}; it must define `{}`", role.signature()), first));
    };
    let is_f32 = |ty: naga::Handle<naga::Type>| {
        matches!(module.types[ty].inner, naga::TypeInner::Scalar(naga::Scalar::F32))
    };
    let type_name = |ty: naga::Handle<naga::Type>| {
        use naga::common::wgsl::TypeContext;
        module.to_ctx().type_to_string(ty)
    };
    let args: Vec<String> = function.arguments.iter().map(|a| type_name(a.ty)).collect();
    let result = function.result.as_ref().map(|r| type_name(r.ty)).unwrap_or_else(|| "nothing".into());
    let args_ok = function.arguments.len() == 1 && is_f32(function.arguments[0].ty);
    let result_ok = function.result.as_ref().is_some_and(|r| is_f32(r.ty));
    if !(args_ok && result_ok) {
        return Err((
            format!(
                "`{wanted}` takes ({}) and returns {result}; it must be `{}`",
                args.join(", "),
                role.signature()
            ),
            Some(module.functions.get_span(handle)),
        ));
    }
    Ok(())
}

/// What only a whole workgroup, a fragment shader or a bound resource can do, which a
/// function of x evaluated one point at a time may not: barriers (undefined behaviour in
/// non-uniform control flow on a GPU, and nothing to wait for here), subgroup operations,
/// atomics, image and ray queries, `discard` and derivatives.
/// The built-in sin and cos a snippet calls, each only where every call takes one f32 (a
/// module-scope `fn sin(x: f32)` then shadows it; WGSL resolves declarations before
/// built-ins), and none where the snippet has a `const`: a constant may call a built-in,
/// never a function. WebGPU promises the built-ins only to 2^-11 absolute.
fn shadowed_trig(source: &str, module: &naga::Module, info: &naga::valid::ModuleInfo) -> Vec<&'static str> {
    use naga::{Expression, MathFunction, Scalar, TypeInner};
    if source.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).any(|w| w == "const") {
        return Vec::new();
    }
    let mut called = [(MathFunction::Cos, "cos", false, true), (MathFunction::Sin, "sin", false, true)];
    for (handle, function) in module.functions.iter() {
        for (_, e) in function.expressions.iter() {
            let Expression::Math { fun, arg, .. } = e else { continue };
            let Some(entry) = called.iter_mut().find(|c| c.0 == *fun) else { continue };
            let scalar =
                matches!(info[handle][*arg].ty.inner_with(&module.types), TypeInner::Scalar(Scalar::F32));
            entry.2 = true;
            entry.3 &= scalar;
        }
    }
    called.iter().filter(|c| c.2 && c.3).map(|c| c.1).collect()
}

fn check_statements(module: &naga::Module) -> Result<(), ShapeError> {
    use naga::Statement as S;
    fn walk(block: &naga::Block) -> Result<(), ShapeError> {
        for (statement, span) in block.span_iter() {
            let refused = match statement {
                S::ControlBarrier(_) | S::MemoryBarrier(_) => {
                    Some("a barrier (workgroupBarrier, storageBarrier, ...)")
                }
                S::WorkGroupUniformLoad { .. } => Some("workgroupUniformLoad"),
                S::SubgroupBallot { .. }
                | S::SubgroupGather { .. }
                | S::SubgroupCollectiveOperation { .. } => Some("a subgroup operation"),
                S::Atomic { .. } | S::ImageAtomic { .. } => Some("an atomic operation"),
                S::ImageStore { .. } => Some("a texture store"),
                S::Kill => Some("discard"),
                S::RayQuery { .. } | S::RayPipelineFunction(_) => Some("a ray query"),
                S::CooperativeStore { .. } => Some("a cooperative matrix store"),
                S::Block(b) => walk(b).map(|_| None)?,
                S::If { accept, reject, .. } => walk(accept).and_then(|_| walk(reject)).map(|_| None)?,
                S::Switch { cases, .. } => cases.iter().try_for_each(|c| walk(&c.body)).map(|_| None)?,
                S::Loop { body, continuing, .. } => {
                    walk(body).and_then(|_| walk(continuing)).map(|_| None)?
                }
                _ => None,
            };
            if let Some(what) = refused {
                return Err((
                    format!(
                        "uses {what}: f(x) is evaluated one point at a time, with no workgroup to wait for or share with; a snippet computes from x alone"
                    ),
                    Some(*span),
                ));
            }
        }
        Ok(())
    }
    for (_, function) in module.functions.iter() {
        walk(&function.body)?;
        for (handle, expression) in function.expressions.iter() {
            if matches!(expression, naga::Expression::Derivative { .. }) {
                return Err((
                    "uses a derivative (dpdx, dpdy, fwidth): those exist in fragment shaders only".into(),
                    Some(function.expressions.get_span(handle)),
                ));
            }
        }
    }
    Ok(())
}

/// WGSL makes an i32 or u32 constant expression that overflows an error (a shader-creation
/// error), but naga folds it with wrapping arithmetic, leaving only the wrapped literal:
/// `2147483647i + 1i` becomes -2147483648. Each folded integer literal whose source is
/// an expression of integer literals alone is evaluated again as an abstract integer (the
/// suffixes taken off: 64 bits, checked) and must equal what was folded.
fn check_integer_constants(source: &str, module: &naga::Module) -> Result<(), ShapeError> {
    let check = |expression: &naga::Expression, span: naga::Span| -> Result<(), ShapeError> {
        let folded = match expression {
            naga::Expression::Literal(naga::Literal::I32(v)) => *v as i64,
            naga::Expression::Literal(naga::Literal::U32(v)) => *v as i64,
            _ => return Ok(()),
        };
        let Some(text) = span.to_range().and_then(|r| source.get(r)) else { return Ok(()) };
        let operators = text.chars().any(|c| "+-*/%<>&|^~(".contains(c))
            && text.trim_start_matches('-').contains(|c: char| !c.is_ascii_alphanumeric());
        let literal_only =
            text.chars().all(|c| c.is_ascii_hexdigit() || "xXiu+-*/%<>&|^~() \t\n".contains(c));
        if !operators || !literal_only {
            return Ok(());
        }
        let stripped: String = text.chars().filter(|c| *c != 'i' && *c != 'u').collect();
        // Typed f64, so naga keeps the constant: exact for any value that fits 32 bits.
        let exact = naga::front::wgsl::parse_str(&format!("const ws_overflow_check: f64 = {stripped};"))
            .ok()
            .and_then(|m| {
                m.global_expressions.iter().find_map(|(_, e)| match e {
                    naga::Expression::Literal(naga::Literal::F64(v)) => Some(*v),
                    _ => None,
                })
            });
        match exact {
            Some(v) if v == folded as f64 => Ok(()),
            // Past 64 bits, or a value the folding wrapped.
            _ => Err((
                format!(
                    "`{}` overflows its integer type (it would wrap to {folded}); WGSL makes an overflowing constant expression an error",
                    text.trim()
                ),
                Some(span),
            )),
        }
    };
    for (handle, expression) in module.global_expressions.iter() {
        check(expression, module.global_expressions.get_span(handle))?;
    }
    for (_, function) in module.functions.iter() {
        for (handle, expression) in function.expressions.iter() {
            check(expression, function.expressions.get_span(handle))?;
        }
    }
    Ok(())
}

/// Inserts `if ws_guard_tripped() { break; }` at the start of every loop body. naga's spans
/// put each loop at its keyword (`for`, `while`, `loop`); its body opens at the first `{`
/// after it outside comments, since loop headers hold no braces.
fn guard_loops(source: &str, module: &naga::Module) -> String {
    fn collect(block: &naga::Block, out: &mut Vec<usize>) {
        for (statement, span) in block.span_iter() {
            match statement {
                naga::Statement::Loop { body, continuing, .. } => {
                    if let Some(range) = span.to_range() {
                        out.push(range.start);
                    }
                    collect(body, out);
                    collect(continuing, out);
                }
                naga::Statement::Block(b) => collect(b, out),
                naga::Statement::If { accept, reject, .. } => {
                    collect(accept, out);
                    collect(reject, out);
                }
                naga::Statement::Switch { cases, .. } => cases.iter().for_each(|c| collect(&c.body, out)),
                _ => {}
            }
        }
    }
    let mut starts = Vec::new();
    for (_, function) in module.functions.iter() {
        collect(&function.body, &mut starts);
    }
    let mut inserts: Vec<usize> = starts.into_iter().filter_map(|s| body_open(source, s)).collect();
    inserts.sort_unstable();
    inserts.dedup();
    let mut out = source.to_string();
    for at in inserts.into_iter().rev() {
        out.insert_str(at + 1, " if ws_guard_tripped() { break; }");
    }
    out
}

/// Byte offset of the first `{` at or after `from`, skipping comments.
fn body_open(source: &str, from: usize) -> Option<usize> {
    let bytes = source.as_bytes();
    let mut i = from;
    while i < bytes.len() {
        match bytes[i] {
            b'{' => return Some(i),
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                i = source[i..].find('\n').map_or(bytes.len(), |n| i + n);
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                i = source[i + 2..].find("*/").map_or(bytes.len(), |n| i + 2 + n + 2);
            }
            _ => i += 1,
        }
    }
    None
}

/// A snippet in a few words for legends: the expression of a lone `return`, else its
/// first characters.
pub fn short_form(source: &str) -> String {
    match lone_return(source) {
        Some(expression) => one_line(&expression, 28),
        None => one_line(source, 28),
    }
}

/// The expression of a function that is a single `return EXPR;`, on one line: what a
/// footer names the function by (`f(x) = 2.0 * x`) instead of its source.
pub fn lone_return(source: &str) -> Option<String> {
    let one = one_line(source, usize::MAX);
    if one.matches("return ").count() != 1 {
        return None;
    }
    let (_, rest) = one.split_once("return ")?;
    let (expression, _) = rest.split_once(';')?;
    Some(expression.trim().to_string())
}

/// A one-parameter function whose body is a single `return EXPR;` as a formula,
/// `fn f(v: f32) -> f32 { return 2.0 * v; }` as `f(v) = 2.0 * v`; None for any other.
pub fn formula(source: &str) -> Option<String> {
    let expression = lone_return(source)?;
    let one = one_line(source, usize::MAX);
    let (head, body) = one.split_once('{')?;
    if !body.trim_start().starts_with("return ") {
        return None;
    }
    let name = head.trim().strip_prefix("fn ")?.split('(').next()?.trim();
    let (_, parameters) = head.split_once('(')?;
    let (parameters, _) = parameters.split_once(')')?;
    let parameter = match parameters.split(',').collect::<Vec<_>>()[..] {
        [one] => one.split(':').next()?.trim(),
        _ => return None,
    };
    Some(format!("{name}({parameter}) = {}", one_line(&expression, 60)))
}

/// The source on one line, shortened to `max` characters, for labels.
pub fn one_line(source: &str, max: usize) -> String {
    let joined = source.split_whitespace().collect::<Vec<_>>().join(" ");
    if joined.chars().count() <= max {
        return joined;
    }
    let cut: String = joined.chars().take(max.saturating_sub(1)).collect();
    format!("{cut}…")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(role: Role, source: &str) -> SnippetError {
        Snippet::new(role, source).unwrap_err()
    }

    #[test]
    fn syntax_and_type_errors_point_into_the_users_text() {
        let e = err(Role::Density, "fn f(x: f32) -> f32 {\n    return x +* 2.0;\n}");
        assert_eq!(e.location.as_ref().map(|l| l.line), Some(2), "{e}");
        assert!(e.report.contains("return x +* 2.0"), "{e}");
        let e = err(Role::Density, "fn f(x: f32) -> f32 {\n  let a: i32 = x;\n  return 1.0;\n}");
        assert_eq!(e.location.as_ref().map(|l| (l.line, l.column)), Some((2, 7)), "{e}");
        assert!(e.message.contains("i32"), "{e}");
        let e = err(Role::Density, "fn f(x: f32) -> f32 { }");
        assert!(e.message.contains("return"), "{e}");
    }

    #[test]
    fn the_function_and_its_signature_are_required() {
        let e = err(Role::Density, "fn g(x: f32) -> f32 { return x; }");
        assert!(e.message.contains("only `g`") && e.message.contains("fn f(x: f32) -> f32"), "{e}");
        let e = err(Role::Density, "fn f(x: i32) -> vec2<f32> { return vec2<f32>(1.0); }");
        assert!(e.message.contains("takes (i32) and returns vec2<f32>"), "{e}");
        let e = err(Role::Inverse, "fn f(x: f32) -> f32 { return x; }");
        assert!(e.message.contains("fn inv(u: f32) -> f32"), "{e}");
        let e = err(Role::Density, "  \n");
        assert!(e.message.contains("empty"), "{e}");
        let e = err(Role::Density, &"// padding\n".repeat(2000));
        assert!(e.message.contains("limited to"), "{e}");
    }

    #[test]
    fn bindings_entry_points_and_library_names_are_refused() {
        let e = err(
            Role::Density,
            "@group(0) @binding(0) var<storage, read_write> b: array<f32>;\nfn f(x: f32) -> f32 { return x; }",
        );
        assert!(e.message.contains("only private variables"), "{e}");
        let e =
            err(Role::Density, "@compute @workgroup_size(1) fn main() {}\nfn f(x: f32) -> f32 { return x; }");
        assert!(e.message.contains("entry point"), "{e}");
        let e = err(
            Role::Density,
            "fn neg_log1m(u: f32) -> f32 { return u; }\nfn f(x: f32) -> f32 { return x; }",
        );
        assert!(e.message.contains("`neg_log1m` is already defined"), "{e}");
        assert_eq!(e.location.map(|l| l.line), Some(1));
    }

    #[test]
    fn workgroup_built_ins_are_refused() {
        for (body, what) in [
            ("workgroupBarrier(); return x;", "a barrier"),
            ("storageBarrier(); return x;", "a barrier"),
            ("if x > 0.5 { workgroupBarrier(); } return x;", "a barrier"),
            ("for (var i = 0; i < 2; i++) { storageBarrier(); } return x;", "a barrier"),
            ("return dpdx(x);", "a derivative"),
        ] {
            let e = err(Role::Density, &format!("fn f(x: f32) -> f32 {{ {body} }}"));
            assert!(e.message.contains(what) && e.location.is_some(), "{body}: {e}");
        }
        let helper = "fn g() { workgroupBarrier(); }\nfn f(x: f32) -> f32 { g(); return x; }";
        assert!(err(Role::Integrand, helper).message.contains("barrier"));
    }

    /// i32 and u32 constant expressions that overflow are errors, as WGSL says; those that
    /// fit, abstract ones and runtime arithmetic (which wraps) are not.
    #[test]
    fn overflowing_integer_constants_are_refused() {
        for body in [
            "let a = 2147483647i + 1i; return x;",
            "let a = 4294967295u + 1u; return x;",
            "let a = 0u - 1u; return x;",
            "let a = 65536i * 65536i; return x;",
            "let a = 1i << 31u; return x + f32(a);",
        ] {
            let e = err(Role::Density, &format!("fn f(x: f32) -> f32 {{ {body} }}"));
            assert!(e.message.contains("overflows") || e.message.contains("overflow"), "{body}: {e}");
        }
        for body in [
            "let a = 2147483646i + 1i; return x + f32(a);",
            "let a = -2147483647i - 1i; return x + f32(a);",
            "let a = 0xffffffffu; return x + f32(a);",
            "let a = (3u + 4u) * 5u; return x + f32(a);",
            "var i = 2147483647i; i = i + 1i; return x;",
        ] {
            let source = format!("fn f(x: f32) -> f32 {{ {body} }}");
            assert!(
                Snippet::new(Role::Density, &source).is_ok(),
                "{body}: {:?}",
                Snippet::new(Role::Density, &source).err()
            );
        }
    }

    #[test]
    fn every_loop_body_is_guarded() {
        let source = "fn f(x: f32) -> f32 {\n  var s = 0.0;\n  for (var i = 0; i < 10; i++) { s += x; }\n  \
                      while s > 0.0 /* { */ { s -= 1.0; }\n  loop { if s > 3.0 { break; } s += 1.0; }\n  return s;\n}\n";
        let snippet = Snippet::new(Role::Density, source).unwrap();
        assert_eq!(snippet.guarded.matches("if ws_guard_tripped() { break; }").count(), 3);
        assert!(snippet.guarded.contains("/* { */ { if ws_guard_tripped()"));
        let kernel = format!("{}\n", snippet.wgsl("user_f"));
        let module = naga::front::wgsl::parse_str(&kernel).unwrap();
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .unwrap();
    }

    /// A snippet's scalar sin and cos are trig.wgsl's in the kernel (which validates with
    /// it); a vector's, a constant's and the user's own sin are left as written.
    #[test]
    fn scalar_sines_and_cosines_are_trigs_own() {
        let kernel = |source: &str| Snippet::new(Role::Density, source).unwrap().wgsl("user_f");
        let both = kernel("fn f(x: f32) -> f32 { return sin(x) * cos(2.0 * x) + 1.0; }");
        assert!(both.contains("fn sin(x: f32) -> f32") && both.contains("fn cos(x: f32) -> f32"), "{both}");
        let module = format!("{}\n{both}", crate::shaders::resolve_imports("trig").unwrap());
        let module = naga::front::wgsl::parse_str(&module).unwrap();
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .unwrap();
        for (source, why) in [
            ("fn f(x: f32) -> f32 { return sin(vec2<f32>(x, 1.0)).x + sin(x) + 1.0; }", "a vector"),
            ("fn f(x: f32) -> f32 { const k = 2.0; return sin(k * x) + 1.0; }", "a const"),
            ("fn sin(x: f32) -> f32 { return x; }\nfn f(x: f32) -> f32 { return sin(x); }", "its own"),
        ] {
            let k = kernel(source);
            assert_eq!(k.matches("fn sin(").count(), source.matches("fn sin(").count(), "{why}: {k}");
        }
    }

    /// A lone return reads as its formula, with the function's own names; anything else is
    /// no formula (its source is shown instead).
    #[test]
    fn a_lone_return_reads_as_a_formula() {
        assert_eq!(
            formula("fn f(v: f32) -> f32 {\n    return 2.0 * v;\n}").as_deref(),
            Some("f(v) = 2.0 * v")
        );
        assert_eq!(
            formula("fn f(x: f32) -> f32 { return sin(x) * sin(x); }").as_deref(),
            Some("f(x) = sin(x) * sin(x)")
        );
        assert_eq!(formula("fn f(x: f32) -> f32 { let y = x; return y; }"), None);
        assert_eq!(formula("fn f(x: f32) -> f32 { if x < 0.5 { return x; } return 1.0; }"), None);
        assert_eq!(formula("fn f(x: f32, y: f32) -> f32 { return x * y; }"), None);
    }
}
