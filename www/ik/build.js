// How this copy of the element is laid out. `www/` serves the raw files (pkg/ldl_ik_bg.wasm,
// models/*/*.safetensors) and fetches them; scripts/dist.sh writes its own version of this file
// into dist/, which ships them as JavaScript modules (ik/packed.js) so that a page on another
// origin whose CSP allows our scripts but not fetches from us (connect-src) still loads them,
// and ships only the `ours` and `compact` models.
export const PACKED = false;
/** The model origins offered when the element has no `origins` attribute. */
export const DEFAULT_ORIGINS = ['ours', 'compact', 'paper-recipe'];
