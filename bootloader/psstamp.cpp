// psstamp: fills in the image descriptor of a linked pscontrol application (boot_format.h,
// docs/bootloader.md) in the ELF itself, so that the .hex made from it afterwards (cmake/avr-image.cmake),
// the ELF that pssim and the tests load, and what avrdude uploads all carry the same length and CRC.
// A host program (C++17, no python on a fresh Debian 12): the top-level build makes it and hands it to
// the AVR ExternalProjects.
//
//   psstamp IMAGE.elf          stamp in place; prints address, length, CRC
//   psstamp --check IMAGE.elf  exit 1 unless the descriptor is there and stamped with the right values
//
// The image is what objcopy -O ihex writes and avrdude uploads: the loadable segments below the AVR's
// data address space (0x800000), at their load addresses (.text, then .data's initial values), gaps 0xFF.
#include <elf.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "boot_format.h"

namespace {

constexpr uint32_t kDataSpace = 0x800000;  // avr-gcc's offset of SRAM addresses; flash is below it

struct Fail {
    std::string what;
};

uint16_t crc16_ccitt_false(uint16_t crc, const uint8_t* p, size_t n) {  // psboot's crc_to, byte by byte
    for (size_t i = 0; i < n; ++i) {
        crc ^= uint16_t(p[i] << 8);
        for (int b = 0; b < 8; ++b) crc = uint16_t(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
    }
    return crc;
}

template <class T>
T at(const std::vector<uint8_t>& f, uint64_t offset) {
    if (offset + sizeof(T) > f.size()) throw Fail{"truncated ELF file"};
    T v;
    std::memcpy(&v, f.data() + offset, sizeof v);
    return v;
}

struct Segment {
    uint32_t load, size, file_offset;
};

struct Image {
    std::vector<uint8_t> file;
    std::vector<Segment> flash;  // the loadable segments in flash
    std::vector<uint8_t> bytes;  // the flash image from address 0
    uint32_t descriptor = 0, expected = 0;
    bool have_descriptor = false, have_expected = false;
    uint32_t descriptor_size = 0;

    void put16(uint32_t address, uint16_t v) {  // into both the image and the ELF file
        for (int i = 0; i < 2; ++i) {
            const uint8_t b = uint8_t(v >> (8 * i));
            bytes[address + i] = b;
            bool written = false;
            for (const auto& s : flash)
                if (address + i >= s.load && address + i < s.load + s.size) {
                    file[s.file_offset + (address + i - s.load)] = b;
                    written = true;
                }
            if (!written) throw Fail{"the descriptor is not in a loadable segment"};
        }
    }
    uint16_t get16(uint32_t address) const { return uint16_t(bytes[address] | bytes[address + 1] << 8); }
};

Image load(const std::string& path) {
    Image img;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Fail{"cannot read it"};
    img.file.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const auto eh = at<Elf32_Ehdr>(img.file, 0);
    if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 || eh.e_ident[EI_CLASS] != ELFCLASS32 ||
        eh.e_ident[EI_DATA] != ELFDATA2LSB || eh.e_machine != EM_AVR)
        throw Fail{"not a 32-bit little-endian AVR ELF file"};

    uint32_t end = 0;
    for (unsigned i = 0; i < eh.e_phnum; ++i) {
        const auto ph = at<Elf32_Phdr>(img.file, eh.e_phoff + uint64_t(i) * eh.e_phentsize);
        if (ph.p_type != PT_LOAD || ph.p_filesz == 0 || ph.p_paddr >= kDataSpace) continue;
        if (uint64_t(ph.p_offset) + ph.p_filesz > img.file.size()) throw Fail{"segment outside the file"};
        img.flash.push_back({ph.p_paddr, ph.p_filesz, ph.p_offset});
        end = std::max(end, ph.p_paddr + ph.p_filesz);
    }
    img.bytes.assign(end, 0xFF);
    for (const auto& s : img.flash)
        std::copy(img.file.begin() + s.file_offset, img.file.begin() + s.file_offset + s.size, img.bytes.begin() + s.load);

    for (unsigned i = 0; i < eh.e_shnum; ++i) {
        const auto sh = at<Elf32_Shdr>(img.file, eh.e_shoff + uint64_t(i) * eh.e_shentsize);
        if (sh.sh_type != SHT_SYMTAB) continue;
        const auto strtab = at<Elf32_Shdr>(img.file, eh.e_shoff + uint64_t(sh.sh_link) * eh.e_shentsize);
        for (uint32_t k = 0; k < sh.sh_size / sizeof(Elf32_Sym); ++k) {
            const auto sym = at<Elf32_Sym>(img.file, sh.sh_offset + uint64_t(k) * sizeof(Elf32_Sym));
            if (uint64_t(strtab.sh_offset) + sym.st_name >= img.file.size()) throw Fail{"bad symbol name"};
            const char* name = reinterpret_cast<const char*>(img.file.data() + strtab.sh_offset + sym.st_name);
            const size_t room = img.file.size() - (strtab.sh_offset + sym.st_name);
            const std::string n(name, strnlen(name, room));
            if (n == "psc_image_descriptor") {
                img.descriptor = sym.st_value, img.descriptor_size = sym.st_size, img.have_descriptor = true;
            } else if (n == "psc_image_descriptor_address" && sym.st_shndx == SHN_ABS) {
                img.expected = sym.st_value, img.have_expected = true;
            }
        }
    }
    if (!img.have_descriptor || !img.have_expected)
        throw Fail{"no psc_image_descriptor (bootloader/app_descriptor.S is not linked in)"};
    if (img.descriptor_size != BOOT_DESCRIPTOR_BYTES) throw Fail{"psc_image_descriptor has the wrong size"};
    if (img.descriptor != img.expected) {
        char m[160];
        std::snprintf(m, sizeof m, "the descriptor landed at 0x%X, psboot reads it at 0x%X (BOOT_DESCRIPTOR_ADDR)",
                      unsigned(img.descriptor), unsigned(img.expected));
        throw Fail{m};
    }
    if (img.descriptor + BOOT_DESCRIPTOR_BYTES > img.bytes.size()) throw Fail{"the descriptor is not in the image"};
    const uint32_t magic = uint32_t(img.get16(img.descriptor)) | uint32_t(img.get16(img.descriptor + 2)) << 16;
    if (magic != BOOT_DESCRIPTOR_MAGIC) throw Fail{"the descriptor has no magic"};
    if (img.bytes.size() > 0xFFFF) throw Fail{"the image is longer than the 16-bit length"};
    return img;
}

// CRC-16/CCITT-FALSE of [0, length) without the two CRC bytes (boot_format.h)
uint16_t image_crc(const Image& img) {
    const uint32_t c = img.descriptor + BOOT_DESCRIPTOR_CRC;
    const uint16_t head = crc16_ccitt_false(0xFFFF, img.bytes.data(), c);
    return crc16_ccitt_false(head, img.bytes.data() + c + 2, img.bytes.size() - c - 2);
}

}  // namespace

int main(int argc, char** argv) {
    const bool check = argc == 3 && std::string(argv[1]) == "--check";
    if (!(argc == 2 || check)) {
        std::fprintf(stderr, "usage: psstamp [--check] IMAGE.elf\n");
        return 2;
    }
    const std::string path = argv[argc - 1];
    try {
        Image img = load(path);
        const uint32_t len_at = img.descriptor + BOOT_DESCRIPTOR_LENGTH, crc_at = img.descriptor + BOOT_DESCRIPTOR_CRC;
        const uint16_t length = uint16_t(img.bytes.size());
        if (check) {
            const uint16_t crc = image_crc(img);  // over the length as stored
            if (img.get16(len_at) != length || img.get16(crc_at) != crc) {
                std::fprintf(stderr, "psstamp: %s: descriptor says length %u crc 0x%04X, the image is %u bytes crc 0x%04X\n",
                             path.c_str(), img.get16(len_at), img.get16(crc_at), length, crc);
                return 1;
            }
        } else {
            img.put16(len_at, length);  // first: the CRC covers the length
            img.put16(crc_at, image_crc(img));
            const std::string tmp = path + ".stamping";
            {
                std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
                out.write(reinterpret_cast<const char*>(img.file.data()), std::streamsize(img.file.size()));
                if (!out) throw Fail{"cannot write " + tmp};
            }
            if (std::rename(tmp.c_str(), path.c_str()) != 0) throw Fail{"cannot replace it"};
        }
        std::printf("psstamp: %s: descriptor at 0x%04X: length %u, crc 0x%04X%s\n", path.c_str(), unsigned(img.descriptor),
                    img.get16(len_at), img.get16(crc_at), check ? " (checked)" : "");
        return 0;
    } catch (const Fail& f) {
        std::fprintf(stderr, "psstamp: %s: %s\n", path.c_str(), f.what.c_str());
        return 1;
    }
}
