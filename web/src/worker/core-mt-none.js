// The single-file build has no threaded core: it runs from file:// (never
// cross-origin isolated) and inlines everything (core-mt.js explains why its
// files cannot be inlined).
export const createThreadedCore = null;
