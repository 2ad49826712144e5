//! Writes a [`Table`] as a Parquet file: to a temporary file of a unique name in the same
//! folder, then renamed, so a reader never sees a half-written table (a crash leaves only a
//! `.tmp` file behind), and concurrent writers never share a temporary file.

use super::error::{Error, Result, TableCause};
use crate::results::table::{Column, Table};
use arrow::array::{ArrayRef, Float64Array, Int64Array, StringArray};
use arrow::datatypes::{DataType, Field, Schema};
use arrow::record_batch::RecordBatch;
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::path::Path;
use std::sync::Arc;

fn to_arrow(table: &Table) -> Result<RecordBatch, arrow::error::ArrowError> {
    let mut fields = Vec::new();
    let mut arrays: Vec<ArrayRef> = Vec::new();
    for (name, col) in &table.columns {
        let (dt, nullable, array): (DataType, bool, ArrayRef) = match col {
            Column::F64(v) => (
                DataType::Float64,
                v.iter().any(Option::is_none),
                Arc::new(v.iter().copied().collect::<Float64Array>()),
            ),
            Column::I64(v) => {
                (DataType::Int64, v.iter().any(Option::is_none), Arc::new(v.iter().copied().collect::<Int64Array>()))
            }
            Column::Str(v) => (
                DataType::Utf8,
                v.iter().any(Option::is_none),
                Arc::new(v.iter().map(Option::as_deref).collect::<StringArray>()),
            ),
        };
        fields.push(Field::new(name, dt, nullable));
        arrays.push(array);
    }
    RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays)
}

/// Encodes `table` as Parquet (zstd), with `metadata` as key–value metadata; `path` names it
/// in errors.
pub fn encode(path: &Path, table: &Table, metadata: &[(String, String)]) -> Result<Vec<u8>> {
    let fail = |cause: TableCause| Error::Table { action: "write", path: path.to_path_buf(), cause };
    let batch = to_arrow(table).map_err(|e| fail(e.into()))?;
    let props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::try_new(3).map_err(|e| fail(e.into()))?))
        .set_key_value_metadata(Some(metadata.iter().map(|(k, v)| KeyValue::new(k.clone(), v.clone())).collect()))
        .build();
    let mut writer = ArrowWriter::try_new(Vec::new(), batch.schema(), Some(props)).map_err(|e| fail(e.into()))?;
    writer.write(&batch).map_err(|e| fail(e.into()))?;
    writer.into_inner().map_err(|e| fail(e.into()))
}

/// Writes `table` to `path` atomically, with `metadata` as Parquet key–value metadata.
pub fn write(path: &Path, table: &Table, metadata: &[(String, String)]) -> Result<()> {
    super::files::write_atomic(path, &encode(path, table, metadata)?)
}

/// The key–value metadata of the Parquet file at `path`, read from its footer alone.
pub fn key_values(path: &Path) -> Result<Vec<(String, String)>> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let file = std::fs::File::open(path).map_err(super::files::io("read", path))?;
    let reader = SerializedFileReader::new(file).map_err(|e| Error::Table {
        action: "read",
        path: path.to_path_buf(),
        cause: e.into(),
    })?;
    Ok(reader
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .into_iter()
        .flatten()
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect())
}

/// Reads a table written by [`write`] (Float64, Int64 and Utf8 columns).
pub fn read(path: &Path) -> Result<Table> {
    decode(path, std::fs::read(path).map_err(super::files::io("read", path))?)
}

/// Decodes the bytes of a Parquet file read from `path` (which names it in errors).
pub fn decode(path: &Path, bytes: Vec<u8>) -> Result<Table> {
    use arrow::array::Array;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let fail = |cause: TableCause| Error::Table { action: "read", path: path.to_path_buf(), cause };
    let reader = ParquetRecordBatchReaderBuilder::try_new(bytes::Bytes::from(bytes))
        .and_then(|b| b.build())
        .map_err(|e| fail(e.into()))?;
    let mut table = Table::default();
    for batch in reader {
        let batch = batch.map_err(|e| fail(e.into()))?;
        let mut part = Table::default();
        for (field, array) in batch.schema().fields().iter().zip(batch.columns()) {
            let any = array.as_any();
            let column = if let Some(a) = any.downcast_ref::<Float64Array>() {
                Column::F64((0..a.len()).map(|i| a.is_valid(i).then(|| a.value(i))).collect())
            } else if let Some(a) = any.downcast_ref::<Int64Array>() {
                Column::I64((0..a.len()).map(|i| a.is_valid(i).then(|| a.value(i))).collect())
            } else if let Some(a) = any.downcast_ref::<StringArray>() {
                Column::Str((0..a.len()).map(|i| a.is_valid(i).then(|| a.value(i).to_string())).collect())
            } else {
                return Err(fail(TableCause::UnsupportedColumn {
                    name: field.name().clone(),
                    data_type: field.data_type().clone(),
                }));
            };
            part = part.with(field.name(), column);
        }
        table.append(part);
    }
    Ok(table)
}
