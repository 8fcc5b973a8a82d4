#include "sim/tissue.h"

namespace af::sim {

const char* tissueName(Tissue tissue) {
  switch (tissue) {
    case Tissue::Air: return "air";
    case Tissue::SoftTissue: return "soft_tissue";
    case Tissue::CorticalBone: return "cortical_bone";
    case Tissue::Diploe: return "diploe";
    case Tissue::Csf: return "csf";
    case Tissue::GreyMatter: return "grey_matter";
    case Tissue::WhiteMatter: return "white_matter";
    case Tissue::Ventricle: return "ventricle";
    case Tissue::Tumour: return "tumour";
    case Tissue::Artery: return "artery";
    case Tissue::Vein: return "vein";
    case Tissue::Aneurysm: return "aneurysm";
    case Tissue::Nidus: return "nidus";
  }
  return "unknown";
}

Tissue tissueFromVesselLabel(VesselLabel label) {
  switch (label) {
    case VesselLabel::None: return Tissue::Air;
    case VesselLabel::Artery: return Tissue::Artery;
    case VesselLabel::Vein: return Tissue::Vein;
    case VesselLabel::Aneurysm: return Tissue::Aneurysm;
    case VesselLabel::Nidus: return Tissue::Nidus;
  }
  return Tissue::Air;
}

VesselLabel vesselLabelFromTissue(Tissue tissue) {
  switch (tissue) {
    case Tissue::Artery: return VesselLabel::Artery;
    case Tissue::Vein: return VesselLabel::Vein;
    case Tissue::Aneurysm: return VesselLabel::Aneurysm;
    case Tissue::Nidus: return VesselLabel::Nidus;
    default: return VesselLabel::None;
  }
}

}  // namespace af::sim
