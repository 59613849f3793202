//! The streaming decoder on arbitrary bytes: it must not panic, and feeding
//! the same bytes in two chunks must give the same lines as in one.
#![no_main]

use jointlab_protocol::{Decoded, LineDecoder};
use libfuzzer_sys::fuzz_target;

fn decode(chunks: &[&[u8]]) -> Vec<Decoded> {
    let mut decoder = LineDecoder::new();
    let mut out = Vec::new();
    for chunk in chunks {
        decoder.feed(chunk, |d| out.push(d));
    }
    decoder.finish(|d| out.push(d));
    out
}

fuzz_target!(|data: &[u8]| {
    let Some((&split, bytes)) = data.split_first() else {
        return;
    };
    let cut = usize::from(split) * bytes.len() / 255;
    let (head, tail) = bytes.split_at(cut.min(bytes.len()));
    assert_eq!(decode(&[bytes]), decode(&[head, tail]));
});
