//! The Recording CSV reader on arbitrary bytes: it must not panic, and what
//! it reads must write back and read again to the same rows.
#![no_main]

use jointlab_protocol::recording::Recording;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(recording) = Recording::parse(data) {
        let text = recording.to_csv();
        let again = Recording::parse(text.as_bytes()).expect("our own output must read back");
        assert_eq!(again.rows, recording.rows);
        assert_eq!(again.to_csv(), text);
    }
});
