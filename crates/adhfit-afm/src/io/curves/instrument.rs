//! The instrument formats recognised by content ([`Instrument`], [`instrument_format`]) and
//! the dispatch to their readers ([`read_instrument`]): AFM Workshop CSV curves and zipped
//! maps, NT-MDT Nova and Optics11 Chiaro text, Asylum Research Igor binary waves, Bruker
//! Nanoscope force files, afmformats' HDF5 export ([`crate::io::instruments`]).

use std::path::Path;

use crate::io::base::options::ReadOptions;
use crate::io::curves::sniff::{extension, first_bytes, is_binary, jpk_extension, IBW_EXTENSION};
use crate::io::instruments::asylum_ibw;
use crate::io::instruments::bruker::assemble as bruker;
use crate::io::instruments::curve::InstrumentCurve;
use crate::io::instruments::source::{file_bytes, is_zip, zip_entries, zip_head, zip_names};
use crate::io::instruments::{afmformats_h5, chiaro, ntmdt_txt, workshop};
use crate::io::text::lines::Failure;
use adhfit_core::error::Result;

/// An instrument format that recognises a file by its content.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Instrument {
    /// An AFM Workshop CSV curve.
    WorkshopCsv,
    /// An AFM Workshop map: a ZIP archive of CSV curves (its entries' names).
    WorkshopMap(Vec<String>),
    /// An NT-MDT Nova text export.
    NtmdtTxt,
    /// An Optics11 Chiaro text export.
    ChiaroTxt,
    /// A ZIP archive holding a Chiaro export (the entry's name).
    ChiaroZip(String),
    /// An Asylum Research force curve: an Igor binary wave.
    AsylumIbw,
    /// A Bruker Nanoscope force curve or force volume (first line `\*Force file list`).
    BrukerNanoscope,
    /// A Bruker Nanoscope image (first line `\*File list`): recognised to be refused.
    BrukerImage,
    /// afmformats' HDF5 export (any HDF5 file: its reader checks the root attributes).
    AfmformatsHdf5,
}

/// The instrument format of `path` by its content (the first 64 KiB; of a ZIP archive that
/// is not a JPK file, its first entry, or its `.txt` entries; of a binary file, a Nanoscope
/// first line or an HDF5 signature), `None` for any other file.
///
/// # Errors
/// [`Error::Io`] if the file cannot be read.
pub(crate) fn instrument_format(path: &Path) -> Result<Option<Instrument>> {
    let head = first_bytes(path, 64 << 10)?;
    if afmformats_h5::sniff(&head) {
        return Ok(Some(Instrument::AfmformatsHdf5));
    }
    if is_zip(&head) {
        if extension(path).is_some_and(|x| jpk_extension(&x)) {
            return Ok(None);
        }
        // An archive the instrument readers cannot list is left to the JPK reader's message.
        let Ok(names) = zip_names(path) else {
            return Ok(None);
        };
        if names.iter().any(|n| n.ends_with("header.properties")) {
            return Ok(None);
        }
        let first = |name: &String| zip_head(path, name, 64 << 10).ok();
        let txt = names.iter().filter(|n| n.to_lowercase().ends_with(".txt"));
        for name in txt.take(16) {
            if first(name).is_some_and(|b| chiaro::sniff(&b)) {
                return Ok(Some(Instrument::ChiaroZip(name.clone())));
            }
        }
        let mut sorted = names.clone();
        sorted.sort();
        return Ok(match sorted.first().and_then(first) {
            Some(b) if workshop::is_map_entry(&b) => Some(Instrument::WorkshopMap(names)),
            _ => None,
        });
    }
    let named_ibw = extension(path).as_deref() == Some(IBW_EXTENSION);
    if asylum_ibw::read::sniff(&head, named_ibw) {
        return Ok(Some(Instrument::AsylumIbw));
    }
    match bruker::sniff(&head) {
        Some(bruker::Kind::Force) => return Ok(Some(Instrument::BrukerNanoscope)),
        Some(bruker::Kind::Image) => return Ok(Some(Instrument::BrukerImage)),
        None => {}
    }
    if is_binary(&head) {
        return Ok(None);
    }
    Ok(if workshop::sniff(&head) {
        Some(Instrument::WorkshopCsv)
    } else if chiaro::sniff(&head) {
        Some(Instrument::ChiaroTxt)
    } else if ntmdt_txt::sniff(&head) {
        Some(Instrument::NtmdtTxt)
    } else {
        None
    })
}

/// Reads the curves of an instrument file (see [`instrument_format`]): the format's name
/// (`afm-workshop`, `ntmdt-txt`, `chiaro-txt`, `asylum-ibw`, `bruker-nanoscope`,
/// `afmformats-hdf5`) and its curves, with the overrides of `opts`; `None` if no instrument
/// format recognises the file.
///
/// # Errors
/// [`Error::Io`] if the file cannot be read; [`Error::Parse`] naming the file (and entry) if
/// the reader refuses it.
pub(crate) fn read_instrument(
    path: &Path,
    opts: &ReadOptions,
) -> Result<Option<(&'static str, Vec<InstrumentCurve>)>> {
    let Some(kind) = instrument_format(path)? else {
        return Ok(None);
    };
    let read = || -> std::result::Result<(&'static str, Vec<InstrumentCurve>), Failure> {
        Ok(match &kind {
            Instrument::WorkshopCsv => (
                "afm-workshop",
                vec![workshop::read_csv(&file_bytes(path)?, opts)?],
            ),
            Instrument::WorkshopMap(names) => {
                ("afm-workshop", workshop::read_map(path, names, opts)?)
            }
            Instrument::NtmdtTxt => (
                "ntmdt-txt",
                vec![ntmdt_txt::read(&file_bytes(path)?, opts)?],
            ),
            Instrument::ChiaroTxt => ("chiaro-txt", vec![chiaro::read(&file_bytes(path)?, opts)?]),
            Instrument::ChiaroZip(name) => {
                let bytes = zip_entries(path, std::slice::from_ref(name))?;
                let c = chiaro::read(&bytes[0], opts).map_err(|e| match e {
                    Failure::Msg(m) => Failure::Msg(format!("entry {name}: {m}")),
                    io => io,
                })?;
                ("chiaro-txt", vec![c])
            }
            Instrument::AsylumIbw => (
                "asylum-ibw",
                vec![asylum_ibw::read::read(&file_bytes(path)?, opts)?],
            ),
            Instrument::BrukerNanoscope => {
                ("bruker-nanoscope", bruker::read(&file_bytes(path)?, opts)?)
            }
            Instrument::BrukerImage => return Err(bruker::IMAGE.into()),
            Instrument::AfmformatsHdf5 => ("afmformats-hdf5", afmformats_h5::read(path, opts)?),
        })
    };
    let mut found = read().map_err(|e| e.at(path))?;
    found.1.iter_mut().for_each(InstrumentCurve::split_at_turn);
    Ok(Some(found))
}
