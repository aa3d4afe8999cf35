/** Arachne's version, recorded in every genome file's provenance (kept equal to package.json's). */
export const ARACHNE_VERSION = '0.1.0';
