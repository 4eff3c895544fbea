//! Where a damaged recording is damaged: a walk over the file's records, independent of the
//! streaming reader (which reads a whole chunk before it can check it, so the byte it stopped at
//! is the end of the damaged chunk, not the damage). Each record's header is checked against the
//! file's size, each record is parsed, each chunk's data is decompressed and checked against its
//! CRC, and each record inside a chunk is parsed; the first that fails is named with its offset.

use mcap::records::{op, Record};
use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

/// Largest record body read (a damaged length field must not make it allocate more).
const LIMIT: u64 = 256 << 20;

/// The first damaged record of a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Damage {
    /// Offset of the damaged record (or of the damaged bytes) in the file.
    pub offset: u64,
    /// What is wrong there, naming the record.
    pub what: String,
}

fn name(opcode: u8) -> String {
    let n = match opcode {
        op::HEADER => "header",
        op::FOOTER => "footer",
        0x03 => "schema",
        0x04 => "channel",
        0x05 => "message",
        op::CHUNK => "chunk",
        0x07 => "message index",
        op::CHUNK_INDEX => "chunk index",
        0x09 => "attachment",
        0x0A => "attachment index",
        0x0B => "statistics",
        0x0C => "metadata",
        0x0D => "metadata index",
        0x0E => "summary offset",
        op::DATA_END => "data end",
        _ => return format!("record of unknown opcode {opcode:#04x}"),
    };
    format!("{n} record")
}

fn at(offset: u64, what: String) -> Option<Damage> {
    Some(Damage { offset, what })
}

/// The first damaged record of the file at `path`; `None` when every record is intact (or the
/// file cannot be opened: the reader says so itself).
pub fn locate(path: &Path) -> Option<Damage> {
    let mut file = File::open(path).ok()?;
    let size = file.metadata().ok()?.len();
    let mut magic = [0u8; 8];
    if file.read_exact(&mut magic).is_err() || magic != mcap::MAGIC {
        return at(0, "the file does not start with the MCAP magic".into());
    }
    let mut offset = 8u64;
    // The data section's own CRC covers the records outside chunks, which have none of their own.
    let mut data_crc = Some(crc32fast::Hasher::new());
    if let Some(h) = data_crc.as_mut() {
        h.update(&magic);
    }
    let mut outside: Vec<(u64, String)> = Vec::new();
    loop {
        if size - offset < 9 {
            // The closing magic after the footer, or a cut.
            return (size - offset != 8).then(|| Damage {
                offset,
                what: format!(
                    "{} bytes where a record or the closing magic belongs",
                    size - offset
                ),
            });
        }
        let mut head = [0u8; 9];
        file.read_exact(&mut head).ok()?;
        let opcode = head[0];
        let len = u64::from_le_bytes(head[1..].try_into().expect("8 bytes"));
        let end = offset + 9 + len;
        if end > size || len > LIMIT {
            return at(
                offset,
                format!(
                    "{} at byte {offset} claims {len} bytes, but the file ends {} bytes after its header \
                     (a damaged length, or a cut)",
                    name(opcode),
                    size - offset - 9
                ),
            );
        }
        let mut body = vec![0u8; len as usize];
        file.read_exact(&mut body).ok()?;
        if let Some(d) = check(opcode, &body, offset) {
            return Some(d);
        }
        if opcode == op::DATA_END {
            let stored = body
                .get(..4)
                .map(|b| u32::from_le_bytes(b.try_into().expect("4")));
            let computed = data_crc.take().map(crc32fast::Hasher::finalize);
            if let (Some(stored), Some(computed)) = (stored, computed) {
                if stored != 0 && stored != computed {
                    return outside_damage(&outside, offset);
                }
            }
        } else if let Some(h) = data_crc.as_mut() {
            h.update(&head);
            h.update(&body);
            if opcode != op::CHUNK && opcode != 0x07 {
                outside.push((offset, label(opcode, &body)));
            }
        }
        if opcode == op::FOOTER {
            let mut tail = Vec::new();
            file.read_to_end(&mut tail).ok()?;
            return (tail != mcap::MAGIC).then(|| Damage {
                offset: end,
                what: format!(
                    "{} bytes after the footer at byte {offset} where the closing magic belongs",
                    tail.len()
                ),
            });
        }
        offset = end;
        file.seek(SeekFrom::Start(offset)).ok()?;
    }
}

/// Every chunk checked out but the data section's CRC does not: the damage is in one of the
/// records outside the chunks (header, schemas, channels, metadata), which carry no CRC of their
/// own.
fn outside_damage(outside: &[(u64, String)], data_end: u64) -> Option<Damage> {
    let first = outside.first().map_or(8, |r| r.0);
    let listed: Vec<String> = outside
        .iter()
        .take(12)
        .map(|(offset, label)| format!("{label} at byte {offset}"))
        .collect();
    let more = outside.len().saturating_sub(listed.len());
    at(
        first,
        format!(
            "every chunk matches its CRC and every record parses, but the data section (bytes 0 \
             to {data_end}) does not match its CRC: one of the {} records outside the chunks is \
             damaged ({}{})",
            outside.len(),
            listed.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        ),
    )
}

/// A record's name, with a metadata record's own name.
fn label(opcode: u8, body: &[u8]) -> String {
    match mcap::parse_record(opcode, body) {
        Ok(Record::Metadata(m)) => format!("metadata record `{}`", m.name),
        Ok(Record::Schema { header, .. }) => format!("schema record `{}`", header.name),
        Ok(Record::Channel(c)) => format!("channel record `{}`", c.topic),
        _ => name(opcode),
    }
}

/// Checks one record (a chunk: its data and every record inside it).
fn check(opcode: u8, body: &[u8], offset: u64) -> Option<Damage> {
    let record = match mcap::parse_record(opcode, body) {
        Ok(r) => r,
        Err(e) => {
            return at(
                offset,
                format!("{} at byte {offset} does not parse: {e}", name(opcode)),
            )
        }
    };
    let Record::Chunk { header, data } = record else {
        return None;
    };
    let chunk = |what: String| at(offset, format!("chunk record at byte {offset}: {what}"));
    let plain = match header.compression.as_str() {
        "" => data.into_owned(),
        "zstd" => match zstd::bulk::decompress(&data, header.uncompressed_size.min(LIMIT) as usize)
        {
            Ok(p) => p,
            Err(e) => return chunk(format!("its zstd data does not decompress ({e})")),
        },
        other => {
            return chunk(format!(
                "compression {other:?} is not one this reader knows"
            ))
        }
    };
    if plain.len() as u64 != header.uncompressed_size {
        return chunk(format!(
            "{} bytes decompressed where its header says {}",
            plain.len(),
            header.uncompressed_size
        ));
    }
    if header.uncompressed_crc != 0 && crc32fast::hash(&plain) != header.uncompressed_crc {
        return chunk(
            "its records do not match the chunk's CRC (damage inside the chunk's data)".into(),
        );
    }
    let mut k = 0usize;
    let mut pos = 0usize;
    while pos < plain.len() {
        let Some(head) = plain.get(pos..pos + 9) else {
            return chunk(format!(
                "its record {k} is cut at byte {pos} of the chunk's data"
            ));
        };
        let len = u64::from_le_bytes(head[1..].try_into().expect("8 bytes")) as usize;
        let Some(inner) = plain.get(pos + 9..pos + 9 + len) else {
            return chunk(format!(
                "its record {k} claims {len} bytes, past the chunk's end"
            ));
        };
        if let Err(e) = mcap::parse_record(head[0], inner) {
            return chunk(format!(
                "its record {k} ({}) does not parse: {e}",
                name(head[0])
            ));
        }
        pos += 9 + len;
        k += 1;
    }
    None
}
