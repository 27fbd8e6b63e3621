//! A sweep table as Parquet (`--format parquet`): the CSV's columns, each typed once for
//! the whole table, and the sidecar ([`Meta`]) as the file's key-value metadata and the
//! Arrow schema's metadata (key [`METADATA_KEY`], the sidecar's JSON text), so one file
//! carries the table and what it means. Written from a finished table's rows (a run's or a merge's): Parquet is not a
//! format rows can be appended to one by one, so `--resume` and `--shard` stay CSV.
//!
//! Types: the sidecar's where it fixes them (`point`, axes, `status`, `reason`); a
//! measure's from its cells — `true`/`false` is boolean, whole numbers int64, numbers
//! (which the table always writes with a point or an exponent) float64, anything else
//! text; a measure with no value on the grid is float64, the type of most. An empty cell
//! is null. Compression: zstd (already in the dependency tree), level 3.

use super::table::{Meta, cells};
use arrow_array::{ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use std::io;
use std::path::Path;
use std::sync::Arc;

/// The key of the sidecar's JSON in the Parquet file's key-value metadata.
pub const METADATA_KEY: &str = "webdyn";

/// The zstd level of the file's column chunks (zstd's default).
const ZSTD_LEVEL: i32 = 3;

/// A column's Parquet type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Int,
    Float,
    Bool,
    Text,
}

impl Kind {
    /// From the sidecar's `dtype`.
    fn of_dtype(dtype: &str) -> Self {
        match dtype {
            "int64" => Kind::Int,
            "float64" => Kind::Float,
            "bool" => Kind::Bool,
            _ => Kind::Text,
        }
    }

    /// From a measure's cells (see the module's docs).
    fn of_cells<'a>(column: impl Iterator<Item = &'a str>) -> Self {
        let (mut any, mut int, mut float, mut boolean) = (false, true, true, true);
        for cell in column.filter(|c| !c.is_empty()) {
            any = true;
            int &= cell.parse::<i64>().is_ok();
            float &= cell.parse::<f64>().is_ok();
            boolean &= cell == "true" || cell == "false";
        }
        match () {
            _ if !any => Kind::Float,
            _ if boolean => Kind::Bool,
            _ if int => Kind::Int,
            _ if float => Kind::Float,
            _ => Kind::Text,
        }
    }

    fn data_type(self) -> DataType {
        match self {
            Kind::Int => DataType::Int64,
            Kind::Float => DataType::Float64,
            Kind::Bool => DataType::Boolean,
            Kind::Text => DataType::Utf8,
        }
    }

    /// The column's array; a cell that does not parse as the type is an error naming it.
    fn array(self, name: &str, column: &[&str]) -> io::Result<ArrayRef> {
        let bad = |cell: &str| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "column {name}: cell \"{}\" is not a {:?}",
                    crate::scene::cap_echo(cell, 40),
                    self.data_type()
                ),
            )
        };
        fn parse<T: std::str::FromStr>(
            column: &[&str],
            bad: impl Fn(&str) -> io::Error,
        ) -> io::Result<Vec<Option<T>>> {
            column
                .iter()
                .map(|c| match *c {
                    "" => Ok(None),
                    c => c.parse().map(Some).map_err(|_| bad(c)),
                })
                .collect()
        }
        Ok(match self {
            Kind::Int => Arc::new(Int64Array::from(parse::<i64>(column, bad)?)),
            Kind::Float => Arc::new(Float64Array::from(parse::<f64>(column, bad)?)),
            Kind::Bool => Arc::new(BooleanArray::from(parse::<bool>(column, bad)?)),
            Kind::Text => Arc::new(StringArray::from(
                column
                    .iter()
                    .map(|c| (!c.is_empty()).then_some(*c))
                    .collect::<Vec<_>>(),
            )),
        })
    }
}

/// Write the table of `meta` with `rows` (CSV lines in grid order, as the table writes
/// them) to `out` as Parquet, atomically (a temporary file renamed into place; nothing
/// is left on an error).
pub fn write<'a>(out: &Path, meta: &Meta, rows: impl Iterator<Item = &'a str>) -> io::Result<()> {
    let rows: Vec<Vec<String>> = rows.map(cells).collect();
    let width = meta.columns.len();
    if let Some((i, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != width) {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("row {i} has {} cells, the table {width} columns", row.len()),
        ));
    }
    let mut fields = Vec::with_capacity(width);
    let mut arrays = Vec::with_capacity(width);
    for (i, column) in meta.columns.iter().enumerate() {
        let cells: Vec<&str> = rows.iter().map(|r| r[i].as_str()).collect();
        let kind = match &column.dtype {
            Some(dtype) => Kind::of_dtype(dtype),
            None => Kind::of_cells(cells.iter().copied()),
        };
        fields.push(Field::new(&column.name, kind.data_type(), true));
        arrays.push(kind.array(&column.name, &cells)?);
    }
    // In the Arrow schema too: Arrow readers (pyarrow's `schema.metadata`) restore the
    // schema from the file's `ARROW:schema` entry, not from its other key-value entries.
    let schema = Arc::new(Schema::new_with_metadata(
        fields,
        [(METADATA_KEY.to_string(), meta.text())].into(),
    ));
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(io::Error::other)?;
    let properties = parquet::file::properties::WriterProperties::builder()
        .set_compression(parquet::basic::Compression::ZSTD(
            parquet::basic::ZstdLevel::try_new(ZSTD_LEVEL).map_err(io::Error::other)?,
        ))
        .set_key_value_metadata(Some(vec![parquet::file::metadata::KeyValue::new(
            METADATA_KEY.to_string(),
            meta.text(),
        )]))
        .build();
    let mut file = crate::record::AtomicFile::create(out)?;
    let mut writer = parquet::arrow::ArrowWriter::try_new(file.writer(), schema, Some(properties))
        .map_err(io::Error::other)?;
    writer.write(&batch).map_err(io::Error::other)?;
    writer.close().map_err(io::Error::other)?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measure_types_come_from_their_cells() {
        assert_eq!(
            Kind::of_cells(["true", "", "false"].into_iter()),
            Kind::Bool
        );
        assert_eq!(Kind::of_cells(["3", "", "12"].into_iter()), Kind::Int);
        assert_eq!(Kind::of_cells(["3.0", "1e-7"].into_iter()), Kind::Float);
        assert_eq!(Kind::of_cells(["box", "loop"].into_iter()), Kind::Text);
        assert_eq!(Kind::of_cells(["", ""].into_iter()), Kind::Float);
    }
}
