#pragma once
/// @file annexb.hpp
/// @brief H.264 Annex B byte streams: NAL units between start codes (ITU-T H.264 B.1).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace clickgo::video::annexb {

/// NAL unit types (H.264 table 7-1) that an access unit of Encoder may hold.
constexpr int kNalSlice = 1;    ///< coded slice of a non-IDR picture
constexpr int kNalIdr = 5;      ///< coded slice of an IDR picture
constexpr int kNalSei = 6;      ///< supplemental enhancement information
constexpr int kNalSps = 7;      ///< sequence parameter set
constexpr int kNalPps = 8;      ///< picture parameter set
constexpr int kNalAud = 9;      ///< access unit delimiter
constexpr int kNalFiller = 12;  ///< filler data

/// @brief One NAL unit found in a byte stream.
struct NalUnit {
  int type = 0;                     ///< nal_unit_type, 0..31
  int ref_idc = 0;                  ///< nal_ref_idc, 0..3
  bool forbidden_bit = false;       ///< forbidden_zero_bit was 1 (the unit is damaged)
  std::size_t offset = 0;           ///< where its header byte is (just after the start code)
  std::size_t size = 0;             ///< header + payload bytes, without trailing zero bytes
  std::size_t start_code_size = 0;  ///< 3 (00 00 01) or 4 (00 00 00 01)
};

/// @brief The NAL units between start codes; bytes before the first start code are not a
/// unit (startsWithStartCode() tells whether there were any). A unit of size 0 (two start
/// codes in a row) is left out.
std::vector<NalUnit> splitNalUnits(const std::uint8_t* data, std::size_t size);
/// @brief True when the bytes begin with 00 00 01 or 00 00 00 01.
bool startsWithStartCode(const std::uint8_t* data, std::size_t size);
/// @brief True for slice NAL units (types 1 to 5).
bool isVcl(int nal_type);
/// @brief The short name of a NAL unit type ("IDR", "SPS", ...; "type 13" for others).
std::string nalTypeName(int nal_type);

/// @brief True when the bytes hold an IDR slice (NAL type 5).
bool isIdr(const std::uint8_t* data, std::size_t size);
/// @brief True when an SPS and a PPS come before the first slice.
bool hasSpsPps(const std::uint8_t* data, std::size_t size);

/// @brief Checks the bytes are one access unit as Encoder makes them: a start code first;
/// no damaged unit; SPS, PPS, SEI and AUD only before the first slice; at least one slice,
/// all IDR or all non-IDR; an IDR has an SPS and a PPS before its slices. Returns "" when
/// so, else what is wrong.
std::string checkAccessUnit(const std::uint8_t* data, std::size_t size);

/// @brief The NAL unit types in order, e.g. "SPS PPS IDR" (for messages and tests).
std::string describe(const std::uint8_t* data, std::size_t size);

}  // namespace clickgo::video::annexb
