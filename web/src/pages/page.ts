// What a page is and what it may use of the workbench. Every page (Workbench, Compare,
// Evaluate, Sweep, Clustering, Live) is a root element the router shows in the centre
// column; the pages other than the workbench reach the library, the open trial and the
// compute worker only through `PageHost`, which the workbench provides.
import type { TrialEntry } from '../model/library';
import type { SegParams } from '../model/seg-params';
import type { LibraryStore } from '../store/db';
import type { ComputeClient } from '../worker/client';
import type { ScoreAgainst } from './score-against';

/** One page: a root element shown in the centre column while its tab is selected. */
export interface Page {
  /** Stable id, used in the location hash (lowercase letters and dashes). */
  readonly id: string;
  /** Tab text. */
  readonly label: string;
  readonly root: HTMLElement;
  /** Called each time the page becomes visible (lazy work starts here). */
  shown?(): void;
  /** Called when another page is selected. */
  hidden?(): void;
}

/** What a page may use of the workbench: the store, the compute worker, the library, the open trial. */
export interface PageHost {
  readonly store: LibraryStore;
  readonly client: ComputeClient;
  /** The annotation set every page scores against (one choice, remembered). */
  readonly scoreAgainst: ScoreAgainst;
  /** The library as last listed (sorted by the store). */
  entries(): readonly TrialEntry[];
  /** Called after every change of the library (add, delete, annotation import). */
  onLibraryChange(listener: () => void): void;
  /** Id of the trial open in the workbench, or null. */
  selectedId(): string | null;
  /** Called after another trial was opened in the workbench. */
  onSelect(listener: (id: string | null) => void): void;
  /** Opens a trial in the workbench; with `show`, switches to the workbench page. */
  open(id: string, show?: boolean): Promise<void>;
  /** Re-reads the library from the store (after a page wrote to it). */
  refresh(): Promise<void>;
  /** The segmentation parameters of the panel (a copy). */
  segParams(): SegParams;
  /** Sets the panel's parameters and re-segments the open trial. */
  setSegParams(p: SegParams): void;
  /** The entries the library's filter shows, in its order. */
  filteredEntries(): readonly TrialEntry[];
  /** Moves the workbench's playhead to `frame` of the open trial (clamped). */
  seek(frame: number): void;
  /** The workbench's playhead frame. */
  frame(): number;
  /** A message at the bottom of the page (`Notices`: `info` fades after 6 s, `warn` after 15 s). */
  notify(message: string, tone?: 'info' | 'warn'): void;
  /**
   * Colours the workbench's computed segments (timeline lane, SSSM squares) by `colour`
   * (trial id, segment) → CSS colour or null for the default; null clears it.
   */
  setSegmentColour(colour: SegmentColourOf | null, key?: SegmentColourKey): void;
}

/** The colour key of a segment colouring for the open trial `trialId` (shown under the timeline). */
export type SegmentColourKey = (trialId: string) => { text: string; items: { colour: string; label: string }[] };

/** A segment's colour on the workbench (e.g. its cluster), or null for the default. */
export type SegmentColourOf = (trialId: string, seg: { startFrame: number; endFrame: number }) => string | null;
