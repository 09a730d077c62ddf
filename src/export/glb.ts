/**
 * Binary glTF (.glb) export of a recorded motion: the skeleton as a node hierarchy (one node per
 * Table 1 bone, named as in skeleton.ts, at its joint) with each bone's shape as a mesh on its
 * node (a rigid skin), and one animation clip: the root's translation and every bone's rotation
 * per frame. Units are metres, y up. Uses three's GLTFExporter; runs in the page and in Node
 * (with the FileReader stand-in below).
 */
import * as THREE from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import type { Motion } from '../core/bvh';
import type { BoneName } from '../core/skeleton';
import { BONES, bone, boneWorldPoint } from '../core/skeleton';
import { quatConjugate, quatMultiply } from '../core/math';
import { shapeGeometry } from './shapeGeometry';

/** Node has Blob but no FileReader, which GLTFExporter uses to read its binary chunks. */
function ensureFileReader(): void {
  if (typeof (globalThis as { FileReader?: unknown }).FileReader !== 'undefined') return;
  class BlobReader {
    result: ArrayBuffer | string | null = null;
    onloadend: (() => void) | null = null;
    readAsArrayBuffer(blob: Blob): void {
      void blob.arrayBuffer().then((buffer) => {
        this.result = buffer;
        this.onloadend?.();
      });
    }
  }
  (globalThis as { FileReader?: unknown }).FileReader = BlobReader;
}

function shapeMesh(name: BoneName, material: THREE.Material): THREE.Mesh {
  const b = bone(name);
  const g = shapeGeometry(b.shape, b.head);
  const mesh = new THREE.Mesh(g, material);
  mesh.name = `${name}-shape`;
  return mesh;
}

/** Builds the scene and clip for a motion (exposed for tests and for the page's preview). */
export function motionScene(motion: Motion, clipName = 'stand-up'): { scene: THREE.Scene; clip: THREE.AnimationClip } {
  const scene = new THREE.Scene();
  const material = new THREE.MeshStandardMaterial({ color: 0xe8dcc6, roughness: 0.6 });
  const nodes = new Map<BoneName, THREE.Object3D>();
  for (const b of BONES) {
    const node = new THREE.Object3D();
    node.name = b.name;
    const parentHead = b.parent ? bone(b.parent).head : ([0, 0, 0] as const);
    node.position.set(b.head[0] - parentHead[0], b.head[1] - parentHead[1], b.head[2] - parentHead[2]);
    node.add(shapeMesh(b.name, material));
    nodes.set(b.name, node);
    (b.parent ? nodes.get(b.parent)! : scene).add(node);
  }
  const times = motion.frames.map((_, i) => i * motion.frameTime);
  const tracks: THREE.KeyframeTrack[] = [];
  const rootPositions: number[] = [];
  for (const frame of motion.frames) rootPositions.push(...boneWorldPoint('Spine1', frame, bone('Spine1').head));
  tracks.push(new THREE.VectorKeyframeTrack('Spine1.position', times, rootPositions));
  for (const b of BONES) {
    const values: number[] = [];
    for (const frame of motion.frames) {
      const own = frame.get(b.body)!.rotation;
      const q = b.parent ? quatMultiply(quatConjugate(frame.get(bone(b.parent).body)!.rotation), own) : own;
      values.push(q[0], q[1], q[2], q[3]);
    }
    tracks.push(new THREE.QuaternionKeyframeTrack(`${b.name}.quaternion`, times, values));
  }
  return { scene, clip: new THREE.AnimationClip(clipName, times[times.length - 1] ?? 0, tracks) };
}

/** The motion as a binary glTF file. */
export async function writeGlb(motion: Motion): Promise<ArrayBuffer> {
  ensureFileReader();
  const { scene, clip } = motionScene(motion);
  const result = await new GLTFExporter().parseAsync(scene, { binary: true, animations: [clip] });
  if (!(result instanceof ArrayBuffer)) throw new Error('GLTFExporter did not return a binary glTF');
  return result;
}
