$schema: "https://json-schema.org/draft/2020-12/schema"
title: slipgait workflow configuration
description: >
  Configuration of the slipgait workflow (config/config.yaml and the files passed
  with --configfile, which override it key by key). Every key is checked before any
  job runs; an unknown key is an error, so a misspelt key cannot be silently ignored.
type: object
additionalProperties: false
required: [energies, book_energy, params, tolerances, mesh, alpha, sweep, regions]
properties:
  energies:
    description: >-
      Total energies to study [J]; one results_dir/E{energy}/ folder each (with a `study`,
      the energy axis of its grid; a study without an energy axis gives one energy here).
    type: array
    minItems: 1
    uniqueItems: true
    items:
      type: number
      exclusiveMinimum: 0
  book_energy:
    description: The energy [J] whose results the book shows; one of energies.
    type: number
    exclusiveMinimum: 0
  params:
    description: Physical parameters of the SLIP (paper Table I; ranges of slipgait.params.PARAM_RANGES).
    type: object
    additionalProperties: false
    required: [m, k, r0, g]
    properties:
      m:
        description: Body mass [kg].
        type: number
        minimum: 1.0e-3
        maximum: 1.0e+6
      k:
        description: Leg stiffness [N m-1].
        type: number
        minimum: 1.0e-3
        maximum: 1.0e+9
      r0:
        description: Rest length of the legs [m].
        type: number
        minimum: 1.0e-3
        maximum: 1.0e+3
      g:
        description: Gravitational acceleration [m s-2].
        type: number
        minimum: 1.0e-3
        maximum: 1.0e+3
  study:
    description: >-
      A parameter study over one or two of k, m, r0, g (their values; optional). The
      parameter sets are the grid of energies and these values, every other parameter at
      params; a set whose k, m, r0 or g differs from params gets the folder
      results_dir/E{energy}_k{k}/ (E820_k12000; slipgait.data.paths.format_param_set), a
      set at params keeps E{energy}/. With one energy the study's axes are these keys
      (dataset k_study.nc), with several the energy and one key (energy_k_study.nc);
      without `study` it is the energy study (energy_study.nc).
    type: object
    additionalProperties: false
    minProperties: 1
    maxProperties: 2
    $defs:
      values:
        type: array
        minItems: 1
        uniqueItems: true
    properties:
      m:
        description: Body masses [kg].
        allOf: [{$ref: "#/properties/study/$defs/values"}]
        items: {type: number, $ref: "#/properties/params/properties/m"}
      k:
        description: Leg stiffnesses [N m-1].
        allOf: [{$ref: "#/properties/study/$defs/values"}]
        items: {type: number, $ref: "#/properties/params/properties/k"}
      r0:
        description: Rest lengths of the legs [m].
        allOf: [{$ref: "#/properties/study/$defs/values"}]
        items: {type: number, $ref: "#/properties/params/properties/r0"}
      g:
        description: Gravitational accelerations [m s-2].
        allOf: [{$ref: "#/properties/study/$defs/values"}]
        items: {type: number, $ref: "#/properties/params/properties/g"}
  tolerances:
    description: Integrator settings (slipgait.Tolerances).
    type: object
    additionalProperties: false
    required: [rtol, atol, t_max]
    properties:
      rtol:
        description: Relative local error tolerance [1] (slipgait.params.TOLERANCE_RANGES).
        type: number
        minimum: 1.0e-14
        maximum: 1.0e-2
      atol:
        description: Absolute local error tolerance [m, m s-1] (slipgait.params.TOLERANCE_RANGES).
        type: number
        minimum: 1.0e-16
        maximum: 1.0e-2
      t_max:
        description: Time limit of one chart [s] (slipgait.params.TOLERANCE_RANGES).
        type: number
        minimum: 1.0e-3
        maximum: 1.0e+3
      max_steps:
        description: >
          Integrator steps, accepted and rejected, allowed in one chart (default of
          slipgait.Tolerances if absent; slipgait.params.TOLERANCE_RANGES).
        type: integer
        minimum: 10
        maximum: 10000000
      method:
        description: >
          Integrator (slipgait.params.TOLERANCE_CHOICES): dop853 (default) or rk45, the
          Dormand-Prince 5(4) pair of the paper's ode45.
        type: string
        enum: [dop853, rk45]
      events:
        description: >
          Event rule: dense (default; guard excursions inside a step are found on the dense
          output) or step_ends (sign changes between step ends only, as ode45 does).
        type: string
        enum: [dense, step_ends]
  mesh:
    type: object
    additionalProperties: false
    required: [n_vertices]
    properties:
      n_vertices:
        description: Vertices of the Delaunay mesh of the energy disk (the paper - 65896).
        type: integer
        minimum: 12
  alpha:
    description: Grid of angles of attack, numpy.linspace(min, max, count) [degree].
    type: object
    additionalProperties: false
    required: [min, max, count]
    properties:
      min:
        type: number
        exclusiveMinimum: 0
        maximum: 90
      max:
        type: number
        exclusiveMinimum: 0
        maximum: 90
      count:
        type: integer
        minimum: 1
  sweep:
    type: object
    additionalProperties: false
    required: [chunks]
    properties:
      chunks:
        description: >
          Number of jobs the angle grid is split into (interleaved: chunk i of n holds
          every n-th angle from the i-th, so the chunks cost about the same); at most
          alpha.count. More chunks than cores keeps every core busy.
        type: integer
        minimum: 1
        maximum: 1000
      threads:
        description: Threads of one sweep job.
        type: integer
        minimum: 1
        default: 1
  regions:
    type: object
    additionalProperties: false
    required: [max_steps]
    properties:
      max_steps:
        description: Cap of the finite-stability step count (the paper - 25).
        type: integer
        minimum: 1
        maximum: 32767
      threads:
        description: Threads of the regions job.
        type: integer
        minimum: 1
        default: 2
  variants:
    description: >-
      Resolution of the claims' variants run (slipgait.analyses.claims.variants, rule
      claim_variants, at the book energy): the coarse mesh and angle grid swept with the
      config's tolerances and with the paper's numerics; every key is optional.
    type: object
    additionalProperties: false
    properties:
      n_vertices: {type: integer, minimum: 12, default: 2000, description: Mesh vertices of the coarse run.}
      alpha_count: {type: integer, minimum: 2, default: 100, description: Angles of the coarse run (alpha min..max of the config).}
      max_steps: {type: integer, minimum: 1, maximum: 32767, default: 25, description: Step cap of the coarse run.}
      threads: {type: integer, minimum: 1, default: 2, description: Threads of the variants job.}
      chains_at_default:
        type: boolean
        default: false
        description: >-
          Also simulate every constant-angle chain at the default resolution (the variants
          mean_over_pairs and paper_failure_rules there; minutes at the default config).
  transition_example:
    description: >-
      Sizes of the 26-step transition example search (keyword arguments of
      slipgait.analyses.transition_example.analyse); every key is optional.
    type: object
    additionalProperties: false
    properties:
      n_vertices: {type: integer, minimum: 12, description: Mesh vertices of the fine maps.}
      check_vertices: {type: integer, minimum: 12, description: Vertices of the impossibility check.}
      n_initial: {type: integer, minimum: 1, description: Initial conditions tried by interpolation.}
      levels: {type: integer, minimum: 1, description: Refinement levels of the search.}
      pool_initial: {type: integer, minimum: 1, description: Initial conditions kept per level.}
      scan_branches: {type: integer, minimum: 1, description: Branches scanned per step.}
      beam_width: {type: integer, minimum: 1, description: Beam width of the constructed example.}
      field_vertices: {type: integer, minimum: 12, description: Vertices of the figure background.}
  atlas:
    description: >-
      The atlas of self-stable gaits (slipgait.analyses.atlas; config/atlas.yaml): fixed
      points of R, W and GR over (alpha, k) at one energy and over (alpha, E) at one leg
      stiffness. Optional; without it the workflow builds no atlas.
    type: object
    additionalProperties: false
    required: [alpha, k_plane, energy_plane]
    $defs:
      grid:
        type: object
        additionalProperties: false
        required: [min, max, count]
        properties:
          min: {type: number, exclusiveMinimum: 0}
          max: {type: number, exclusiveMinimum: 0}
          count: {type: integer, minimum: 1}
    properties:
      alpha:
        description: Angles of attack of every row, numpy.linspace(min, max, count) [degree].
        allOf: [{$ref: "#/properties/atlas/$defs/grid"}]
        properties:
          min: {maximum: 90}
          max: {maximum: 90}
      k_plane:
        description: The (alpha, k) plane at one energy.
        type: object
        additionalProperties: false
        required: [energy, k]
        properties:
          energy:
            description: Energy of the plane [J].
            type: number
            exclusiveMinimum: 0
          k:
            description: Leg stiffnesses, numpy.linspace(min, max, count) [N m-1].
            $ref: "#/properties/atlas/$defs/grid"
      energy_plane:
        description: The (alpha, E) plane at one leg stiffness.
        type: object
        additionalProperties: false
        required: [k, energy]
        properties:
          k:
            description: Leg stiffness of the plane [N m-1].
            type: number
            exclusiveMinimum: 0
          energy:
            description: Energies, numpy.linspace(min, max, count) [J].
            $ref: "#/properties/atlas/$defs/grid"
      n_grid:
        description: Points of the diameter vy = 0 scanned for fixed points at every angle.
        type: integer
        minimum: 3
        default: 401
      threads:
        description: Threads of the atlas job.
        type: integer
        minimum: 1
        default: 2
  results_dir:
    description: Folder of all results, relative to the working directory.
    type: string
    minLength: 1
    pattern: "^[^{}]+$"
    default: results
