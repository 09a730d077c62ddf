/** DOM side of the page: status line, messages, settings form, Table 2, the fitness chart. */
import type { GenerationRecord } from '../core/evolution';
import { WORST_FITNESS } from '../core/fitness';
import type { PageSettings } from './pageSettings';

const $ = <T extends HTMLElement>(selector: string) => document.querySelector(selector) as T;

export class StandupUi {
  readonly status = $<HTMLParagraphElement>('#status');
  readonly messages = $<HTMLDivElement>('#messages');
  readonly banner = $<HTMLDivElement>('#banner');
  readonly form = $<HTMLFormElement>('#settings');
  readonly pauseButton = $<HTMLButtonElement>('#pause');
  readonly stepButton = $<HTMLButtonElement>('#step');
  readonly resetButton = $<HTMLButtonElement>('#reset');
  private readonly tbody = $<HTMLTableSectionElement>('#table2 tbody');
  private readonly chart = $<HTMLCanvasElement>('#chart');
  private rows: GenerationRecord[] = [];
  private populationSize = 10;

  showMessage(text: string, kind: 'warning' | 'error' = 'warning'): void {
    const p = document.createElement('p');
    p.className = kind;
    p.textContent = text;
    this.messages.appendChild(p);
  }

  clearMessages(): void {
    this.messages.replaceChildren();
  }

  fillForm(s: PageSettings): void {
    const set = (name: string, value: string) => {
      const el = this.form.elements.namedItem(name) as HTMLInputElement | HTMLSelectElement;
      el.value = value;
      el.removeAttribute('aria-invalid');
    };
    set('seed', String(s.run.seed));
    set('population', String(s.run.populationSize));
    set('max-generations', String(s.run.maxGenerations));
    set('sigma', String(s.run.sigma));
    set('replace', String(s.run.replace));
    set('propagation', s.run.propagation);
    set('speed', s.speed);
  }

  formValue(name: string): string | null {
    const el = this.form.elements.namedItem(name) as HTMLInputElement | HTMLSelectElement | null;
    return el ? el.value.trim() : null;
  }

  markInvalid(names: readonly string[]): void {
    for (const name of names) (this.form.elements.namedItem(name) as HTMLElement | null)?.setAttribute('aria-invalid', 'true');
  }

  reset(populationSize: number): void {
    this.rows = [];
    this.populationSize = populationSize;
    this.tbody.replaceChildren();
    this.banner.hidden = true;
    this.drawChart();
  }

  addGeneration(r: GenerationRecord): void {
    this.rows.push(r);
    this.tbody.querySelector('tr.current')?.classList.remove('current');
    const tr = document.createElement('tr');
    tr.className = 'current';
    tr.dataset.generation = String(r.generation);
    for (const text of [r.generation, r.best, r.replaced.join(',') || '–', r.passed.join(',') || '–', `${r.standing}/${r.fitness.length}`]) {
      const td = document.createElement('td');
      td.textContent = String(text);
      tr.appendChild(td);
    }
    // Follow the newest row inside the table only (scrollIntoView would also scroll the side
    // panel), and only if the reader was already at the bottom rather than reading older rows.
    const wrap = this.tbody.closest('#table-wrap') as HTMLElement;
    const atBottom = wrap.scrollHeight - wrap.scrollTop - wrap.clientHeight < 40;
    this.tbody.appendChild(tr);
    if (atBottom) wrap.scrollTop = wrap.scrollHeight;
    this.drawChart();
  }

  /** Best Ψ and mean Ψ (left axis, m) and skeletons standing (right axis) per generation. */
  drawChart(): void {
    const c = this.chart;
    const ctx = c.getContext('2d')!;
    const w = c.width;
    const h = c.height;
    const pad = { l: 34, r: 28, t: 10, b: 22 };
    ctx.clearRect(0, 0, w, h);
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, w, h);
    const rows = this.rows;
    const finite = (f: number[]) => f.filter((v) => Number.isFinite(v) && v < WORST_FITNESS);
    const best = rows.map((r) => Math.min(...finite(r.fitness), Infinity));
    const mean = rows.map((r) => {
      const f = finite(r.fitness);
      return f.length ? f.reduce((a, b) => a + b, 0) / f.length : NaN;
    });
    const maxPsi = Math.max(1, ...mean.filter(Number.isFinite), ...best.filter(Number.isFinite));
    const n = Math.max(2, rows.length);
    const x = (i: number) => pad.l + ((w - pad.l - pad.r) * i) / (n - 1);
    const yPsi = (v: number) => h - pad.b - ((h - pad.t - pad.b) * v) / maxPsi;
    const yStand = (v: number) => h - pad.b - ((h - pad.t - pad.b) * v) / this.populationSize;
    ctx.strokeStyle = '#d5dbe3';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(pad.l, pad.t);
    ctx.lineTo(pad.l, h - pad.b);
    ctx.lineTo(w - pad.r, h - pad.b);
    ctx.lineTo(w - pad.r, pad.t);
    ctx.stroke();
    ctx.fillStyle = '#55606c';
    ctx.font = '10px system-ui, sans-serif';
    ctx.fillText(`Ψ ${maxPsi.toFixed(1)} m`, 2, pad.t + 8);
    ctx.fillText('0', pad.l - 10, h - pad.b);
    ctx.fillText(String(this.populationSize), w - pad.r + 4, pad.t + 8);
    ctx.fillText('generation', w / 2 - 24, h - 6);
    const line = (values: number[], y: (v: number) => number, color: string) => {
      ctx.strokeStyle = color;
      ctx.lineWidth = 2;
      ctx.beginPath();
      let started = false;
      values.forEach((v, i) => {
        if (!Number.isFinite(v)) return;
        if (started) ctx.lineTo(x(i), y(v));
        else ctx.moveTo(x(i), y(v));
        started = true;
      });
      ctx.stroke();
      ctx.fillStyle = color;
      values.forEach((v, i) => {
        if (Number.isFinite(v)) ctx.fillRect(x(i) - 2, y(v) - 2, 4, 4);
      });
    };
    line(mean, yPsi, '#7b8794');
    line(best, yPsi, '#e53935');
    line(rows.map((r) => r.standing), yStand, '#2fbf4f');
  }
}
