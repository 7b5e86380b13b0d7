//! A writer of "newc" cpio archives, the format the Linux kernel unpacks
//! as its initramfs (Documentation/driver-api/early-userspace/buffer-format.rst):
//! per entry a 110-byte ASCII header, the NUL-terminated name, the data,
//! each padded to a multiple of 4 bytes; a `TRAILER!!!` entry ends it.
//!
//! Writing it here keeps the runner free of a `cpio` program and of a
//! staging directory holding copies of the test binaries.
use std::io::{self, Write};

const S_IFDIR: u32 = 0o040000;
const S_IFREG: u32 = 0o100000;
const S_IFCHR: u32 = 0o020000;

pub struct Writer<W: Write> {
    out: W,
    next_ino: u32,
    written: u64,
}

impl<W: Write> Writer<W> {
    pub fn new(out: W) -> Self {
        Self {
            out,
            next_ino: 1,
            written: 0,
        }
    }

    /// A directory. The kernel does not create missing parents: add each
    /// directory before what it holds.
    pub fn dir(&mut self, path: &str) -> io::Result<()> {
        self.entry(path, S_IFDIR | 0o755, 2, (0, 0), &[])
    }

    /// A regular file with permission bits `perm` (e.g. 0o755).
    pub fn file(&mut self, path: &str, perm: u32, data: &[u8]) -> io::Result<()> {
        self.entry(path, S_IFREG | perm, 1, (0, 0), data)
    }

    /// A character device node, e.g. /dev/console (5, 1).
    pub fn char_dev(&mut self, path: &str, major: u32, minor: u32) -> io::Result<()> {
        self.entry(path, S_IFCHR | 0o600, 1, (major, minor), &[])
    }

    /// Writes the trailer and returns the output and the archive's size.
    pub fn finish(mut self) -> io::Result<(W, u64)> {
        self.entry("TRAILER!!!", 0, 1, (0, 0), &[])?;
        self.out.flush()?;
        Ok((self.out, self.written))
    }

    fn entry(
        &mut self,
        path: &str,
        mode: u32,
        nlink: u32,
        rdev: (u32, u32),
        data: &[u8],
    ) -> io::Result<()> {
        let name = path.trim_start_matches('/');
        let ino = self.next_ino;
        self.next_ino += 1;
        let size = u32::try_from(data.len())
            .map_err(|_| io::Error::other(format!("{path}: larger than newc's 4 GiB")))?;
        // ino mode uid gid nlink mtime filesize devmajor devminor
        // rdevmajor rdevminor namesize check
        let fields = [
            ino,
            mode,
            0,
            0,
            nlink,
            0,
            size,
            0,
            0,
            rdev.0,
            rdev.1,
            name.len() as u32 + 1,
            0,
        ];
        let mut header = String::from("070701");
        for field in fields {
            header.push_str(&format!("{field:08x}"));
        }
        self.put(header.as_bytes())?;
        self.put(name.as_bytes())?;
        self.put(&[0])?;
        self.pad()?;
        self.put(data)?;
        self.pad()
    }

    fn put(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.out.write_all(bytes)?;
        self.written += bytes.len() as u64;
        Ok(())
    }

    fn pad(&mut self) -> io::Result<()> {
        let n = (4 - self.written % 4) % 4;
        self.put(&[0; 3][..n as usize])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_are_laid_out_as_the_kernel_reads_them() {
        let mut cpio = Writer::new(Vec::new());
        cpio.dir("/bin").unwrap();
        cpio.file("/bin/x", 0o755, b"hello").unwrap();
        cpio.char_dev("/dev/console", 5, 1).unwrap();
        let (bytes, size) = cpio.finish().unwrap();
        assert_eq!(size as usize, bytes.len());
        assert_eq!(bytes.len() % 4, 0);

        // First entry: header, "bin\0", padded to 4 (110 + 4 = 114 -> 116).
        let header = std::str::from_utf8(&bytes[..110]).unwrap();
        assert!(header.starts_with("070701"));
        let field = |h: &str, i: usize| u32::from_str_radix(&h[6 + 8 * i..14 + 8 * i], 16).unwrap();
        assert_eq!(field(header, 1), 0o040755, "mode");
        assert_eq!(field(header, 11), 4, "namesize counts the NUL");
        assert_eq!(&bytes[110..114], b"bin\0");

        // Second entry starts aligned: "bin/x\0" ends at 116+110+6 = 232,
        // then the data, padded from 237 to 240.
        let second = std::str::from_utf8(&bytes[116..226]).unwrap();
        assert_eq!(field(second, 1), 0o100755);
        assert_eq!(field(second, 6), 5, "filesize");
        assert_eq!(&bytes[232..237], b"hello");

        let third = std::str::from_utf8(&bytes[240..350]).unwrap();
        assert_eq!((field(third, 9), field(third, 10)), (5, 1), "rdev");
        let tail = String::from_utf8_lossy(&bytes[bytes.len() - 16..]);
        assert!(tail.contains("TRAILER!!!"));
    }
}
