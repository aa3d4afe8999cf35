declare module '*/wasm/dist/arachne-ammo.js' {
  const createArachneAmmo: (options: object) => Promise<unknown>;
  export default createArachneAmmo;
}
