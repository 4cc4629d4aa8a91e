//! The `reproduce` report: tables, CSV files, figures.
