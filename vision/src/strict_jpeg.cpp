// libjpeg reports errors and warnings through callbacks; both jump back to one small function.
#include "strict_jpeg.hpp"

#include <algorithm>
#include <csetjmp>
#include <cstddef>
#include <cstdio>

// After <cstdio> and <cstddef>: jpeglib.h uses FILE and size_t without declaring them.
#include <jerror.h>
#include <jpeglib.h>

namespace ptzcov::vision::detail {

namespace {

// Trivially destructible, as everything a longjmp skips over must be.
struct StrictErrors {
  jpeg_error_mgr pub;  // first: libjpeg hands the callbacks a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX + 32];
};

// The bytes in chunks smaller than 512 (jdhuff.c's BUFSIZE): with at least 512 bytes buffered
// per block of an MCU, libjpeg-turbo takes its fast Huffman path, which decodes an invalid code
// as zero without a warning. Chunks keep it on the checking path, which costs about a tenth of
// the decoding time and gives the same pixels for a good image.
constexpr std::size_t kChunk = 256;

struct ChunkedSource {
  jpeg_source_mgr pub;  // first: libjpeg hands the callbacks a pointer to it
  const std::uint8_t* data;
  std::size_t size;
  std::size_t next;  // where the chunk after the current one starts
};

void source_start(j_decompress_ptr) {}
void source_end(j_decompress_ptr) {}

boolean source_fill(j_decompress_ptr cinfo) {
  static constexpr JOCTET kEndOfImage[] = {0xFF, JPEG_EOI};
  auto* src = reinterpret_cast<ChunkedSource*>(cinfo->src);
  if (src->next >= src->size) {
    // What jpeg_mem_src does at the end of the data: a warning (here an error), then a marker.
    cinfo->err->msg_code = JWRN_JPEG_EOF;
    cinfo->err->emit_message(reinterpret_cast<j_common_ptr>(cinfo), -1);
    src->pub.next_input_byte = kEndOfImage;
    src->pub.bytes_in_buffer = sizeof kEndOfImage;
    return TRUE;
  }
  const std::size_t n = std::min(kChunk, src->size - src->next);
  src->pub.next_input_byte = src->data + src->next;
  src->pub.bytes_in_buffer = n;
  src->next += n;
  return TRUE;
}

void source_skip(j_decompress_ptr cinfo, long count) {
  auto* src = reinterpret_cast<ChunkedSource*>(cinfo->src);
  if (count <= 0) return;
  const auto n = static_cast<std::size_t>(count);
  if (n <= src->pub.bytes_in_buffer) {
    src->pub.next_input_byte += n;
    src->pub.bytes_in_buffer -= n;
    return;
  }
  src->next = std::min(src->size, src->next + (n - src->pub.bytes_in_buffer));
  src->pub.bytes_in_buffer = 0;  // the next read calls source_fill
}

struct Target {
  std::uint8_t* pixels;
  std::size_t stride;
  JDIMENSION width, height;
  J_COLOR_SPACE space;
};

[[noreturn]] void fail(j_common_ptr cinfo) {
  auto* errors = reinterpret_cast<StrictErrors*>(cinfo->err);
  char text[JMSG_LENGTH_MAX];
  errors->pub.format_message(cinfo, text);
  std::snprintf(errors->message, sizeof errors->message, "corrupt jpeg: %s", text);
  std::longjmp(errors->jump, 1);
}

// Level -1 is a warning, which for libjpeg covers corrupt entropy-coded data, a premature end
// and a broken progression: it would go on and return noise. An unknown JFIF version number
// says nothing about the pixels.
void on_message(j_common_ptr cinfo, int level) {
  if (level < 0 && cinfo->err->msg_code != JWRN_JFIF_MAJOR) fail(cinfo);
}

// The only function with a setjmp: it holds no object with a destructor, and nothing it changes
// after setjmp is read after the jump.
bool run(jpeg_decompress_struct& cinfo, StrictErrors& errors, ChunkedSource& source,
         const Target& t) {
  if (setjmp(errors.jump) != 0) return false;
  jpeg_create_decompress(&cinfo);
  cinfo.src = &source.pub;
  jpeg_read_header(&cinfo, TRUE);
  if (cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK) {
    std::snprintf(errors.message, sizeof errors.message, "unsupported jpeg: CMYK colour");
    return false;
  }
  cinfo.out_color_space = t.space;
  jpeg_start_decompress(&cinfo);
  if (cinfo.output_width != t.width || cinfo.output_height != t.height) {
    std::snprintf(errors.message, sizeof errors.message,
                  "corrupt jpeg: the frame is %ux%u, its first header said %ux%u",
                  cinfo.output_width, cinfo.output_height, t.width, t.height);
    return false;
  }
  // Straight into the caller's rows, several at a time (libjpeg returns up to its own
  // buffer's height).
  JSAMPROW rows[16];
  while (cinfo.output_scanline < cinfo.output_height) {
    const JDIMENSION n = std::min<JDIMENSION>(16, cinfo.output_height - cinfo.output_scanline);
    for (JDIMENSION i = 0; i < n; ++i) rows[i] = t.pixels + (cinfo.output_scanline + i) * t.stride;
    jpeg_read_scanlines(&cinfo, rows, n);
  }
  jpeg_finish_decompress(&cinfo);
  return true;
}

}  // namespace

bool decode_jpeg_strict(std::span<const std::uint8_t> bytes, cv::Mat& out, std::string& error) {
  CV_Assert((out.type() == CV_8UC1 || out.type() == CV_8UC3) && !out.empty());
  StrictErrors errors{};
  jpeg_decompress_struct cinfo{};
  cinfo.err = jpeg_std_error(&errors.pub);
  errors.pub.error_exit = fail;
  errors.pub.emit_message = on_message;
  ChunkedSource source{};
  source.pub.init_source = source_start;
  source.pub.fill_input_buffer = source_fill;
  source.pub.skip_input_data = source_skip;
  source.pub.resync_to_restart = jpeg_resync_to_restart;
  source.pub.term_source = source_end;
  source.data = bytes.data();
  source.size = bytes.size();
  const Target target{out.data, out.step[0], static_cast<JDIMENSION>(out.cols),
                      static_cast<JDIMENSION>(out.rows),
                      out.channels() == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR};
  const bool ok = run(cinfo, errors, source, target);
  // Safe after a failure anywhere, even inside jpeg_create_decompress.
  jpeg_destroy_decompress(&cinfo);
  if (!ok) error = errors.message;
  return ok;
}

}  // namespace ptzcov::vision::detail
