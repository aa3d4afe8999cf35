/**
 * Share links: the genome file's JSON, deflated (fflate) and base64url-encoded
 * into the URL fragment (#genome=...). The fragment never reaches a server, so
 * a static host needs nothing; decoding validates like any other file.
 */
import { deflateSync, inflateSync, strFromU8, strToU8 } from 'fflate';
import { GENOME_LIMITS } from '../../evolve/files/genome-schema.js';
import { parseGenomeFile, serializeGenomeFile, type GenomeFile } from '../../evolve/files/genome-file.js';

export const SHARE_KEY = 'genome';

export class ShareLinkError extends Error {
  override name = 'ShareLinkError';
}

function toBase64Url(bytes: Uint8Array): string {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text: string): Uint8Array {
  if (!/^[A-Za-z0-9_-]*$/.test(text)) throw new ShareLinkError('the link is damaged: it contains characters a share link never has');
  const b64 = text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4);
  let bin: string;
  try { bin = atob(b64); } catch { throw new ShareLinkError('the link is damaged: not valid base64'); }
  return Uint8Array.from(bin, (c) => c.charCodeAt(0));
}

export function encodeShare(file: GenomeFile): string {
  return toBase64Url(deflateSync(strToU8(serializeGenomeFile(file)), { level: 9 }));
}

/** The genome in a share fragment; throws ShareLinkError or GenomeFileError with a readable message. */
export function decodeShare(payload: string): GenomeFile {
  const bytes = fromBase64Url(payload);
  // Bounded inflate: a tiny link must not expand into gigabytes (zip bomb). fflate stops at the
  // buffer's end silently, so a full buffer means the data was too large.
  const cap = GENOME_LIMITS.textChars * 3;
  let out: Uint8Array;
  try {
    out = inflateSync(bytes, { out: new Uint8Array(cap) });
  } catch {
    throw new ShareLinkError('the link is damaged: its genome data does not decompress');
  }
  if (out.length >= cap) throw new ShareLinkError('the link carries more data than a genome file may hold');
  return parseGenomeFile(strFromU8(out));
}

export function shareUrl(file: GenomeFile, base: string = location.href): string {
  const url = new URL(base);
  url.hash = `${SHARE_KEY}=${encodeShare(file)}`;
  return url.toString();
}

/** The share payload in a location hash, or null when the hash carries none. */
export function sharePayload(hash: string): string | null {
  const params = new URLSearchParams(hash.replace(/^#/, ''));
  return params.get(SHARE_KEY);
}
