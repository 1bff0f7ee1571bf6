//! Reports computed by the library, for the CLI (and Python) to print,
//! tabulate and plot: [`suspension`], the chapter-2 report of one mass on N
//! identical elements (`gwsus report` on a `[suspension]` file), and
//! [`assembly`], the report of a 6-DOF assembly (`gwsus report` on an
//! assembly model), with its mode table in [`mode_table`].

pub mod assembly;
pub mod finite;
pub mod mode_table;
pub mod suspension;

/// What a report does with an element whose stress is above its
/// material's breaking strength (thesis sec. 2.3.1): the same severity in
/// both report formats. Above the working stress (25 % or 50 % of breaking)
/// is a warning in both.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Overstress {
    /// An error naming the element, its stress and the strength (default).
    #[default]
    Refuse,
    /// Report it anyway (the design study of an element that would break);
    /// the report's warnings say so.
    Allow,
}

/// Format a number for tables and messages: 4 significant digits in fixed
/// notation from 1e-3 to 1e5, otherwise scientific with 3 decimals
/// (`"0"` for zero).
pub fn format_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".to_string()
    } else if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}
