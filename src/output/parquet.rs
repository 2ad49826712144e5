//! Writes a [`Table`] as a Parquet file: to a temporary file in the same folder, then renamed,
//! so a reader never sees a half-written table (a crash leaves only a `.tmp` file behind).

use super::table::{Column, Table};
use crate::error::{Error, Result};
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
            Column::F64(v) => {
                (DataType::Float64, v.iter().any(Option::is_none), Arc::new(Float64Array::from(v.clone())))
            }
            Column::I64(v) => (DataType::Int64, v.iter().any(Option::is_none), Arc::new(Int64Array::from(v.clone()))),
            Column::Str(v) => (DataType::Utf8, v.iter().any(Option::is_none), Arc::new(StringArray::from(v.clone()))),
        };
        fields.push(Field::new(name, dt, nullable));
        arrays.push(array);
    }
    RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays)
}

/// Writes `table` to `path` atomically, with `metadata` as Parquet key–value metadata.
pub fn write(path: &Path, table: &Table, metadata: &[(String, String)]) -> Result<()> {
    let fail = |reason: String| Error::Table { path: path.to_path_buf(), reason };
    let batch = to_arrow(table).map_err(|e| fail(e.to_string()))?;
    let props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::try_new(3).map_err(|e| fail(e.to_string()))?))
        .set_key_value_metadata(Some(metadata.iter().map(|(k, v)| KeyValue::new(k.clone(), v.clone())).collect()))
        .build();
    let tmp = path.with_extension("parquet.tmp");
    let io = |source| Error::Io { path: tmp.clone(), source };
    let file = std::fs::File::create(&tmp).map_err(io)?;
    let mut writer = ArrowWriter::try_new(file, batch.schema(), Some(props)).map_err(|e| fail(e.to_string()))?;
    writer.write(&batch).map_err(|e| fail(e.to_string()))?;
    let file = writer.into_inner().map_err(|e| fail(e.to_string()))?;
    file.sync_all().map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|source| Error::Io { path: path.to_path_buf(), source })
}

/// Reads a table written by [`write`] (Float64, Int64 and Utf8 columns).
pub fn read(path: &Path) -> Result<Table> {
    use arrow::array::Array;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let fail = |reason: String| Error::Table { path: path.to_path_buf(), reason };
    let file = std::fs::File::open(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    let reader =
        ParquetRecordBatchReaderBuilder::try_new(file).and_then(|b| b.build()).map_err(|e| fail(e.to_string()))?;
    let mut table = Table::default();
    for batch in reader {
        let batch = batch.map_err(|e| fail(e.to_string()))?;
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
                return Err(fail(format!("column `{}` has unsupported type {}", field.name(), field.data_type())));
            };
            part = part.with(field.name(), column);
        }
        table.append(part);
    }
    Ok(table)
}
