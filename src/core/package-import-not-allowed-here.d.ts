// The target of the `paths` entries in the tsconfig files that keep packages out of a layer
// (every package out of src/core, three.js out of src/physics and src/worker, Rapier out of
// src/app and src/export). This file is deliberately not a module, so an import of such a package
// fails the type check with "File '…/package-import-not-allowed-here.d.ts' is not a module."
// It declares nothing.
