//! The header (`docs/FORMAT.md`, "Layout"): magic, version, header size, the parameter
//! block, the section table and the header's CRC-32. [`encode`] builds it; a reader
//! validates it with the one sequence both [`super::DataFile::open`] and
//! [`super::DataFile::read_params`] use: [`check_prefix`] (magic, version, declared
//! size), [`checked_body`] (CRC) and [`read_params`] (the parameter block).

use super::bytes::{Get, Put};
use super::params::{DataParams, get_params, put_params};
use super::sections::{ENTRY_BYTES, SectionBody, table_entries};
use super::{MAGIC, SECTION_ALIGN, VERSION};
use crate::error::FormatError;

/// Bytes of the header's fixed start: magic, version, header size.
pub(super) const PREFIX_BYTES: usize = 16;
/// The smallest header: the prefix and the CRC.
pub(super) const MIN_HEADER_BYTES: usize = 20;

/// The header of a file holding `params` and `bodies` (in that order).
pub(super) fn encode(params: &DataParams, bodies: &[SectionBody<'_>]) -> Vec<u8> {
    let mut head = Put(Vec::new());
    head.0.extend_from_slice(&MAGIC);
    head.u32(VERSION);
    head.u32(0); // header size, patched below
    put_params(&mut head, params);
    head.u32(bodies.len() as u32);
    let header_size = head.0.len() + ENTRY_BYTES * bodies.len() + 4;
    let entries = table_entries(header_size.next_multiple_of(SECTION_ALIGN), bodies);
    head.0.extend_from_slice(&entries);
    head.0[12..16].copy_from_slice(&(header_size as u32).to_le_bytes());
    let crc = crc32fast::hash(&head.0);
    head.u32(crc);
    head.0
}

/// Checks the magic and the version of the header's first [`PREFIX_BYTES`] bytes
/// (`prefix` holds at least those) and returns the header size it declares.
pub(super) fn check_prefix(prefix: &[u8]) -> Result<usize, FormatError> {
    if prefix[..8] != MAGIC {
        return Err(FormatError::BadMagic);
    }
    let version = u32::from_le_bytes(prefix[8..12].try_into().unwrap());
    if version != VERSION {
        return Err(FormatError::WrongVersion {
            found: version,
            expected: VERSION,
        });
    }
    Ok(u32::from_le_bytes(prefix[12..16].try_into().unwrap()) as usize)
}

/// The whole `header` (at least [`MIN_HEADER_BYTES`] long) checked against the CRC-32
/// of its last 4 bytes: the bytes the CRC covers.
pub(super) fn checked_body(header: &[u8]) -> Result<&[u8], FormatError> {
    let size = header.len();
    let stored = u32::from_le_bytes(header[size - 4..].try_into().unwrap());
    let found = crc32fast::hash(&header[..size - 4]);
    if stored != found {
        return Err(FormatError::Corrupted {
            section: "header",
            found,
            expected: stored,
        });
    }
    Ok(&header[..size - 4])
}

/// The parameters of a checked header `body`, and a reader after them (at the section
/// table).
pub(super) fn read_params(body: &[u8]) -> Result<(DataParams, Get<'_>), FormatError> {
    let mut g = Get {
        b: body,
        at: PREFIX_BYTES,
    };
    let params = get_params(&mut g)?;
    Ok((params, g))
}
