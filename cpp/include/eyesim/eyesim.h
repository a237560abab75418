// eyesim: the human eye plant of Filip, Stanev & Moustakas (2018) on Simbody.
#pragma once

#include "eyesim/controller.h"
#include "eyesim/curves.h"
#include "eyesim/dynamics.h"
#include "eyesim/geodesic.h"
#include "eyesim/integrator.h"
#include "eyesim/muscle.h"
#include "eyesim/parameters.h"
#include "eyesim/plant.h"
#include "eyesim/simulation.h"
#include "eyesim/statics.h"
#include "eyesim/tissue.h"
