// The chunk decompressors for @mcap/core's readers (their decompressHandlers option): @mcap/core 2.2.2 itself
// depends on no decompressor and refuses a compressed chunk without one. zstd (what the project's logs use) by
// fzstd: pure JavaScript and synchronous, as the readers call it, so that the replay page bundles it without a
// WebAssembly file; it is also a second zstd implementation beside the writer's libzstd.
import { decompress } from "fzstd";

export const decompressHandlers = {
  zstd: (buffer, decompressedSize) => {
    const out = decompress(buffer, new Uint8Array(Number(decompressedSize)));
    if (out.byteLength !== Number(decompressedSize)) {
      throw new Error(`zstd chunk: ${out.byteLength} bytes decompressed, the chunk declares ${decompressedSize}`);
    }
    return out;
  },
};
