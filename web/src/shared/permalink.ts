// The permalink codec every page shares: a page's state (JSON) in the `s`
// parameter of its hash, `#/<page>?s=<state>`.
//
// Links are written compressed: `z1.` followed by the UTF-8 JSON deflated
// (`CompressionStream("deflate-raw")`, no dependency) in base64url without
// padding. Links from before are plain base64url-encoded JSON; they always
// start `eyJ` (`{"`) and never contain a `.`, so the prefix tells the two
// apart and both are read. What the JSON holds (its own version, the
// request) is each page's to check.

/** The prefix of a compressed state: format 1 of the deflate-raw encoding. */
const COMPRESSED = "z1.";

/** Bytes as base64url without padding. */
function toBase64Url(bytes: Uint8Array): string {
  let binary = "";
  for (const byte of bytes) binary += String.fromCharCode(byte);
  return btoa(binary).replaceAll("+", "-").replaceAll("/", "_").replace(/=+$/, "");
}

/** The inverse of `toBase64Url`; throws on text that is not base64url. */
function fromBase64Url(text: string): Uint8Array<ArrayBuffer> {
  const base64 = text.replaceAll("-", "+").replaceAll("_", "/");
  const binary = atob(base64 + "=".repeat((4 - (base64.length % 4)) % 4));
  return Uint8Array.from(binary, (c) => c.charCodeAt(0));
}

/** `bytes` through a compression or decompression stream. */
async function through(bytes: Uint8Array<ArrayBuffer>, stream: CompressionStream | DecompressionStream): Promise<Uint8Array> {
  const out = new Response(new Blob([bytes]).stream().pipeThrough(stream));
  return new Uint8Array(await out.arrayBuffer());
}

/** A state as the `s` parameter of a permalink (compressed). */
export async function encodeState(state: unknown): Promise<string> {
  const json = new TextEncoder().encode(JSON.stringify(state));
  return COMPRESSED + toBase64Url(await through(json, new CompressionStream("deflate-raw")));
}

/**
 * Reads an `s` parameter, compressed or from before compression, into its
 * JSON value; rejects with a reason a person can read when it is not one.
 */
export async function decodeState(param: string): Promise<unknown> {
  let text: string;
  try {
    const compressed = param.startsWith(COMPRESSED);
    let bytes: Uint8Array = fromBase64Url(compressed ? param.slice(COMPRESSED.length) : param);
    if (compressed) bytes = await through(bytes as Uint8Array<ArrayBuffer>, new DecompressionStream("deflate-raw"));
    text = new TextDecoder("utf-8", { fatal: true }).decode(bytes);
  } catch {
    throw new Error("the link's state is not an encoded state (was it cut short?)");
  }
  try {
    return JSON.parse(text) as unknown;
  } catch {
    throw new Error("the link's state is not JSON (was it cut short?)");
  }
}

/** The `s` parameter of a `#/<page>?s=…` hash, if any. */
export function stateParam(hash: string): string | null {
  const query = hash.indexOf("?");
  if (query < 0) return null;
  return new URLSearchParams(hash.slice(query + 1)).get("s");
}
