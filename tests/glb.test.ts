/**
 * glTF round trip: three's GLTFLoader reads the exported .glb back, and at sampled frames every
 * bone joint's world position, and a vertex of every bone's part of the skinned mesh, match the
 * recorded simulation within 1 cm.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { InProcessEvaluator } from '../src/physics/inProcessEvaluator';
import { recordExportMotion } from '../src/worker/recordMotion';
import { TEST_ENGINE } from './testEngine';
import { jointPositions } from '../src/export/bvh';
import type { Motion } from '../src/core/body';
import { ACTIVE_BONES, BONE_NAMES, DEFAULT_BURST, boneWorldPoint, genesPerBone, noImpulseGenome } from '../src/core/body';
import { writeGlb } from '../src/export/glb';

let motion: Motion;

beforeAll(async () => {
  const genome = noImpulseGenome(DEFAULT_BURST);
  const j = ACTIVE_BONES.indexOf('Spine2');
  for (let k = 1; k <= DEFAULT_BURST.count; k++) genome[j * genesPerBone(DEFAULT_BURST) + k] = 68;
  motion = await recordExportMotion(await InProcessEvaluator.create(TEST_ENGINE, DEFAULT_BURST, 'subtree'), genome, {
    fps: 30,
    withIntro: false,
    holdSeconds: 0,
  });
});

describe('binary glTF export', () => {
  it("reads back in three's GLTFLoader with one clip and every bone within 1 cm of the simulation", async () => {
    const glb = await writeGlb(motion);
    expect(new TextDecoder().decode(new Uint8Array(glb, 0, 4))).toBe('glTF');
    const gltf = await new Promise<GLTF>((resolve, reject) => new GLTFLoader().parse(glb, '', resolve, reject));
    expect(gltf.animations).toHaveLength(1);
    const nodes = new Map<string, THREE.Object3D>();
    gltf.scene.traverse((o) => nodes.set(o.name, o));
    for (const name of BONE_NAMES) expect(nodes.has(name)).toBe(true);
    let skin: THREE.SkinnedMesh | undefined;
    gltf.scene.traverse((o) => {
      if ((o as THREE.SkinnedMesh).isSkinnedMesh) skin = o as THREE.SkinnedMesh;
    });
    expect(skin).toBeDefined();
    expect(skin!.skeleton.bones.map((b) => b.name)).toEqual([...BONE_NAMES]);
    // One vertex of each bone's part of the skin, with its bind (standing reference) position.
    const joints = skin!.geometry.getAttribute('skinIndex');
    const probes = BONE_NAMES.map((name, index) => {
      let vertex = 0;
      while (joints.getX(vertex) !== index) vertex++;
      const bind = new THREE.Vector3().fromBufferAttribute(skin!.geometry.getAttribute('position') as THREE.BufferAttribute, vertex);
      return { name, vertex, bind: bind.toArray() as [number, number, number] };
    });
    let worstSkin = 0;
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const action = mixer.clipAction(gltf.animations[0]!);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    const v = new THREE.Vector3();
    let worst = 0;
    for (let k = 0; k < 12; k++) {
      const f = Math.round((k * (motion.frames.length - 1)) / 11);
      mixer.setTime(f * motion.frameTime);
      gltf.scene.updateMatrixWorld(true);
      const expected = jointPositions(motion.frames[f]!);
      for (const name of BONE_NAMES) {
        nodes.get(name)!.getWorldPosition(v);
        const e = expected.get(name)!;
        worst = Math.max(worst, Math.hypot(v.x - e[0], v.y - e[1], v.z - e[2]));
      }
      skin!.skeleton.update(); // the bone matrices a renderer would upload
      for (const p of probes) {
        // getVertexPosition applies the skin: the vertex where a renderer would draw it.
        skin!.getVertexPosition(p.vertex, v).applyMatrix4(skin!.matrixWorld);
        const e = boneWorldPoint(p.name, motion.frames[f]!, p.bind);
        worstSkin = Math.max(worstSkin, Math.hypot(v.x - e[0], v.y - e[1], v.z - e[2]));
      }
    }
    console.log(`glTF skin: largest vertex error ${(worstSkin * 1000).toFixed(3)} mm`);
    expect(worstSkin).toBeLessThan(0.01);
    console.log(`glTF round trip: ${glb.byteLength} bytes, largest bone error ${(worst * 1000).toFixed(3)} mm`);
    expect(worst).toBeLessThan(0.01);
  });
});
