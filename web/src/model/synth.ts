// The synthetic database the generator makes (the same bytes as `handseg generate`,
// docs/cli.md): which people, which set-ups, which seed.

/** A synthetic database to generate: people 1…`subjects`, which set-ups, the seed. */
export interface SynthPlanConfig {
  subjects: number;
  setup: 'controlled' | 'uncontrolled' | 'both';
  seed: number;
}
