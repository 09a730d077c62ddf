/**
 * The task's seat under every skeleton of the row (src/core/task): the slab the physics
 * simulates, and four legs under it that it does not (the slab stands on nothing in the world:
 * the legs only show what a reader expects of a chair). One instanced mesh for the slabs and one
 * for the legs, so a row of 100 seats is two draw calls.
 */
import * as THREE from 'three';
import type { Box } from '../core/body';
import type { SeatOffset } from './rowLayout';

/** Mid brown, lit: about 3:1 against the ground, so the seat reads as a thing apart from the floor. */
const WOOD = 0x7a5536;
/** Each leg's side (m) and how far it stands in from the slab's corners. */
const LEG_SIDE = 0.035;
const LEG_INSET = 0.03;

export class SeatMeshes {
  readonly meshes: THREE.InstancedMesh[];
  private readonly geometries: THREE.BufferGeometry[];
  private readonly material: THREE.MeshStandardMaterial;

  constructor(seat: Box, offsets: readonly SeatOffset[]) {
    const size = [seat.max[0] - seat.min[0], seat.max[1] - seat.min[1], seat.max[2] - seat.min[2]] as const;
    const centre = [(seat.min[0] + seat.max[0]) / 2, (seat.min[1] + seat.max[1]) / 2, (seat.min[2] + seat.max[2]) / 2] as const;
    const legHeight = seat.min[1];
    this.material = new THREE.MeshStandardMaterial({ color: WOOD, roughness: 0.8 });
    const slabGeometry = new THREE.BoxGeometry(size[0], size[1], size[2]);
    const legGeometry = new THREE.BoxGeometry(LEG_SIDE, legHeight, LEG_SIDE);
    this.geometries = [slabGeometry, legGeometry];
    const slabs = new THREE.InstancedMesh(slabGeometry, this.material, offsets.length);
    const legs = new THREE.InstancedMesh(legGeometry, this.material, offsets.length * 4);
    const m = new THREE.Matrix4();
    const dx = size[0] / 2 - LEG_INSET - LEG_SIDE / 2;
    const dz = size[2] / 2 - LEG_INSET - LEG_SIDE / 2;
    offsets.forEach((o, k) => {
      slabs.setMatrixAt(k, m.makeTranslation(centre[0] + o.x, centre[1], centre[2] + o.z));
      let leg = 0;
      for (const sx of [-1, 1])
        for (const sz of [-1, 1])
          legs.setMatrixAt(k * 4 + leg++, m.makeTranslation(centre[0] + o.x + sx * dx, legHeight / 2, centre[2] + o.z + sz * dz));
    });
    for (const mesh of [slabs, legs]) {
      mesh.castShadow = true;
      mesh.receiveShadow = true;
      mesh.instanceMatrix.needsUpdate = true;
    }
    slabs.name = 'seats';
    legs.name = 'seat-legs';
    this.meshes = [slabs, legs];
  }

  dispose(): void {
    for (const g of this.geometries) g.dispose();
    this.material.dispose();
  }
}
