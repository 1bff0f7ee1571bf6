//! Reports computed by the library, for the CLI (and Python) to print,
//! tabulate and plot: [`suspension`], the chapter-2 report of one mass on N
//! identical elements (`gwsus report` on a `[suspension]` file).

pub mod suspension;
